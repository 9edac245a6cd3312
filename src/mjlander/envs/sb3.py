"""Stable-Baselines3 on mjlander's vector environment (``pip install mjlander[train]``).

Stable-Baselines3 takes its own VecEnv, not a gymnasium VectorEnv: it resets a finished
sub-environment in the step that ended it and wants the finished episode's last observation
under ``terminal_observation`` in that sub-environment's info dict (a list of dicts, one per
sub-environment), with ``TimeLimit.truncated`` telling a time limit from a termination (its
value bootstrap differs). MjlanderVectorEnv with autoreset_mode "same_step" does the first
(mjlander.envs.vector); ``sb3_step`` turns its batched step into the second, and
``Sb3VecEnv(...)`` (made by ``vec_env``) is the VecEnv around it. The adapter is ours because
Stable-Baselines3 has none for gymnasium's vector environments (its ``DummyVecEnv`` would step
num_envs single environments one by one: the batch on mujoco.batch is what is fast here).

Seeding follows Stable-Baselines3: ``VecEnv.seed(s)`` then ``reset()`` starts sub-environment
i's first episode with seed s + i, as MjlanderVectorEnv.reset(seed=s) does; its later episodes
take s + i + e num_envs.

``sb3_step`` needs no Stable-Baselines3 (the test suite checks it without the training
extra); ``vec_env`` imports it.
"""

from __future__ import annotations

import numpy as np


def sb3_step(obs, rewards, terminated, truncated, infos, num_envs):
    """A same-step vector environment's step as Stable-Baselines3's VecEnv.step_wait returns it:
    (obs float32 (n, d), rewards float32 (n,), dones bool (n,), infos: a list of n dicts).
    A finished sub-environment's dict holds ``terminal_observation`` (its episode's last
    observation, float32), ``TimeLimit.truncated`` (the time limit ended it, not a
    termination) and ``episode_report`` (MjlanderVectorEnv's report: status, reason, seed)."""
    dones = np.asarray(terminated, bool) | np.asarray(truncated, bool)
    out: list[dict] = [{} for _ in range(num_envs)]
    final = infos.get("final_obs")
    report = infos.get("final_info", {})
    for i in np.flatnonzero(dones):
        if final is None or not infos["_final_obs"][i]:
            raise ValueError(f"sub-environment {i} ended without its final observation: the "
                             "vector environment must reset in the same step "
                             "(autoreset_mode='same_step')")
        out[i]["terminal_observation"] = np.asarray(final[i], np.float32)
        out[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        out[i]["episode_report"] = _row(report, i)
    return (np.asarray(obs, np.float32), np.asarray(rewards, np.float32), dones, out)


def _row(info: dict, i: int) -> dict:
    """Sub-environment i's entries of a vector environment's info dict (gymnasium's: arrays
    with a "_key" mask each; a landing's touchdown report nested as such a dict)."""
    return {k: _row(v, i) if isinstance(v, dict) else v[i] for k, v in info.items()
            if not k.startswith("_") and info[f"_{k}"][i]}


def vec_env(num_envs: int, scenario="hover", action: str = "thrust_attitude", set=None,
            action_repeat: int = 1, aligned_resets: bool = False):
    """A Stable-Baselines3 VecEnv of num_envs sub-environments of MjlanderVectorEnv (its
    arguments), resetting in the same step."""
    try:
        from stable_baselines3.common.vec_env import VecEnv
    except ImportError:
        raise ImportError("the training extra is not installed: pip install "
                          "'mjlander[train]' (stable-baselines3 and torch)") from None
    from mjlander.envs.vector import MjlanderVectorEnv

    class Sb3VecEnv(VecEnv):
        """MjlanderVectorEnv (same-step autoreset) as a Stable-Baselines3 VecEnv."""

        def __init__(self):
            self.venv = MjlanderVectorEnv(num_envs, scenario=scenario, action=action, set=set,
                                          autoreset_mode="same_step",
                                          action_repeat=action_repeat,
                                          aligned_resets=aligned_resets)
            super().__init__(num_envs, self.venv.single_observation_space,
                             self.venv.single_action_space)
            self._actions = None

        def reset(self):
            seed = self._seeds[0] if self._seeds and self._seeds[0] is not None else None
            obs, _ = self.venv.reset(seed=seed)
            self._reset_seeds()
            return np.asarray(obs, np.float32)

        def step_async(self, actions):
            self._actions = np.asarray(actions, float)

        def step_wait(self):
            return sb3_step(*self.venv.step(self._actions), self.num_envs)

        def close(self):
            self.venv.close()

        def get_attr(self, attr_name, indices=None):
            return [getattr(self.venv, attr_name)] * len(self._get_indices(indices))

        def set_attr(self, attr_name, value, indices=None):
            setattr(self.venv, attr_name, value)

        def env_method(self, method_name, *args, indices=None, **kwargs):
            raise NotImplementedError("the sub-environments share one batch: no per-environment "
                                      f"method ({method_name})")

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._get_indices(indices))

    return Sb3VecEnv()
