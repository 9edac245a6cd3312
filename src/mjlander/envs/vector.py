"""MjlanderVectorEnv: num_envs episodes stepped together on mujoco.batch, with gymnasium's
next-step autoreset.

The loop has one clock per batch, so sub-environments that reset at different times cannot
share one: the environments whose episodes start at the same step form a cohort, one batch
(mjlander.envs.episodes.Episodes) of their rows, and every step() steps each live cohort once
(one Batch.step for all when they started together, as after reset()). A cohort ends when all
its rows have. Sub-environment i's episode e flies seed s + i + e num_envs after reset(seed=s),
and equals MjlanderEnv reset with that seed, bit for bit.

autoreset_mode "same_step" (gymnasium's AutoresetMode.SAME_STEP, which Stable-Baselines3's
VecEnv contract wants: mjlander.envs.sb3) starts a finished row's next episode in the step that
ended it: the step returns the new episode's first observation, and the finished episode's last
observation and report under infos["final_obs"] and infos["final_info"].

aligned_resets (same_step only; for training): a sub-environment that restarts alone is a
cohort of one, stepped alone ever after, so that a batch whose early episodes fail at random
steps ends up as num_envs batches of one (PPO's throughput fell to a third: docs/envs.md).
With aligned_resets, every episode still running when the episodes started at reset() (or at
the last alignment) reach the scenario's duration is cut there (truncated, status
"interrupted", reason "aligned reset"), and all sub-environments start their next episodes
together, in one batch. A cut episode is a time limit to a learner (its value bootstrapped);
an episode that starts at an alignment flies the whole duration.
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from mjlander.envs.episodes import Episodes
from mjlander.envs.single import _repeat, boxes, load
from mjlander.sim.pool import BatchPool
from mjlander.vehicle.model import for_scenario


class MjlanderVectorEnv(VectorEnv):
    """num_envs sub-environments of MjlanderEnv (same arguments) on batched simulations."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 1, scenario="ship_landing",
                 action: str = "thrust_attitude", set=None, render_mode=None,
                 autoreset_mode="next_step", action_repeat: int = 1,
                 aligned_resets: bool = False):
        if render_mode is not None:
            raise ValueError(f"render_mode: none is supported, got {render_mode!r}")
        modes = {"next_step": AutoresetMode.NEXT_STEP, "same_step": AutoresetMode.SAME_STEP,
                 AutoresetMode.NEXT_STEP: AutoresetMode.NEXT_STEP,
                 AutoresetMode.SAME_STEP: AutoresetMode.SAME_STEP}
        mode = modes.get(autoreset_mode)
        if mode is None:
            raise ValueError(f"autoreset_mode: next_step or same_step, got {autoreset_mode!r}")
        self.metadata = dict(self.metadata, autoreset_mode=mode)
        self._same_step = mode == AutoresetMode.SAME_STEP
        if aligned_resets and not self._same_step:
            raise ValueError("aligned_resets: needs autoreset_mode 'same_step'")
        self.aligned_resets = bool(aligned_resets)
        if int(num_envs) < 1:
            raise ValueError(f"num_envs: must be >= 1, got {num_envs}")
        self.num_envs = int(num_envs)
        self.scenario = load(scenario, set)
        self.action = action
        self.action_repeat = _repeat(action_repeat)
        self._plant = for_scenario(self.scenario)   # compiled once, for every episode
        # and batches reused: at most num_envs / nsim of a size are running at once
        self._pool = BatchPool(self._plant.model, keep=self.num_envs)
        self.render_mode = None
        self.single_observation_space, self.single_action_space = boxes(self.scenario, action)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._cohorts: list[tuple[Episodes, np.ndarray]] = []   # (batch, its rows' envs)
        self._seed = np.zeros(self.num_envs, np.int64)         # the next episode's seed
        self._autoreset = np.zeros(self.num_envs, bool)
        # steps from one alignment to the next: an aligned episode's own time limit
        periods = int(round(self.scenario.simulation.duration
                            / self.scenario.simulation.control_period))
        self._align_every = -(-periods // self.action_repeat)
        self._since_align = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=None if np.ndim(seed) else seed)   # a seed per row: given as is
        if seed is None:
            seed = int(self.np_random.integers(2 ** 31))
        seeds = (np.asarray(seed, np.int64) if np.ndim(seed)
                 else int(seed) + np.arange(self.num_envs, dtype=np.int64))
        self._close_cohorts()
        self._seed = seeds.copy()
        self._autoreset[:] = False
        envs = np.arange(self.num_envs)
        self._start(envs)
        self._since_align = 0
        return self._cohorts[0][0].obs.copy(), {"seed": seeds.copy()}

    def step(self, actions):
        actions = np.asarray(actions, dtype=float).reshape(self.num_envs, -1)
        obs = np.zeros((self.num_envs, self.single_observation_space.shape[0]))
        rew = np.zeros(self.num_envs)
        term = np.zeros(self.num_envs, bool)
        trunc = np.zeros(self.num_envs, bool)
        infos: dict = {}
        restart = np.flatnonzero(self._autoreset)
        live = []
        finished = []
        for ep, envs in self._cohorts:
            was = ~ep.done
            o, r, te, tr, ended = ep.step(actions[envs])
            e = envs[was]
            obs[e], rew[e], term[e], trunc[e] = o[was], r[was], te[was], tr[was]
            for row in np.flatnonzero(ended):
                env = int(envs[row])
                if self._same_step:
                    infos = self._add_info(infos, {"final_obs": o[row].copy(),
                                                   "final_info": ep.report(row)}, env)
                    finished.append(env)
                else:
                    infos = self._add_info(infos, ep.report(row), env)
            if not self._same_step:
                self._autoreset[envs[ended]] = True
            if ep.done.all():
                ep.close()
            else:
                live.append((ep, envs))
        self._since_align += 1
        if self.aligned_resets and self._since_align >= self._align_every:
            for ep, envs in live:   # cut: all start again together
                for row in np.flatnonzero(~ep.done):
                    env = int(envs[row])
                    trunc[env] = True
                    report = {"status": "interrupted", "reason": "aligned reset",
                              "seed": int(ep.seeds[row]), "sim_time": float(ep.view.t)}
                    infos = self._add_info(infos, {"final_obs": ep.obs[row].copy(),
                                                   "final_info": report}, env)
                    finished.append(env)
                ep.close()
            live = []
            self._since_align = 0
        self._cohorts = live
        if self._same_step and finished:   # their next episodes start now
            restart = np.array(sorted(finished))
        if len(restart):   # these return their new episode's start
            self._autoreset[restart] = False
            ep = self._start(restart)
            obs[restart] = ep.obs
        return obs, rew, term, trunc, infos

    def true_error(self) -> np.ndarray:
        """Each sub-environment's vehicle less its reference position now, m (num_envs, 3), from
        MuJoCo's state, not the sensors (NaN for one about to reset): what a metric scores."""
        out = np.full((self.num_envs, 3), np.nan)
        for ep, envs in self._cohorts:
            keep = ~ep.done
            a = ep.sim.plant.qpos_adr
            err = ep.sim.qpos[:, a:a + 3] - ep.view.setpoint.pos
            out[envs[keep]] = err[keep]
        return out

    def autopilot_action(self) -> np.ndarray:
        """The cascade's position loops' demand now, as thrust_attitude actions (num_envs, 4)
        (zeros for sub-environments about to reset)."""
        out = np.zeros((self.num_envs, 4))
        for ep, envs in self._cohorts:
            keep = ~ep.done
            out[envs[keep]] = ep.autopilot_action()[keep]
        return out

    def close_extras(self, **kwargs):
        self._close_cohorts()

    def _start(self, envs: np.ndarray) -> Episodes:
        ep = Episodes(self.scenario, self._seed[envs], self.action, self._plant,
                      self.action_repeat, self._pool)
        self._seed[envs] += self.num_envs
        self._cohorts.append((ep, envs))
        return ep

    def _close_cohorts(self) -> None:
        for ep, _ in self._cohorts:
            ep.close()
        self._cohorts = []
