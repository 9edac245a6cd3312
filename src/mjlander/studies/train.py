"""PPO on mjlander's environments with Stable-Baselines3 (``mjlander train``; the training extra,
``pip install 'mjlander[train]'``).

The policy flies the environment's actions (mjlander.envs.spaces: attitude_offset by default)
on MjlanderVectorEnv's batch through mjlander.envs.sb3's VecEnv, with Stable-Baselines3's own
VecMonitor (episode returns and lengths) and VecNormalize (running mean and variance of the
observations and of the discounted return; saved beside the policy, and applied, frozen, when
it is evaluated). Seeded: the same seed, timesteps and options give the same policy on the same
machine (Stable-Baselines3 seeds torch, numpy and the environment; torch on the CPU).

Writes into the output folder: progress.csv (Stable-Baselines3's logger), checkpoints/ (the
policy and the normaliser every fifth of the run), policy.zip and vecnormalize.pkl (the end),
learning_curve.png (the mean episode return over the timesteps) and evaluation.json: on a path,
the Table 4 metric of the deterministic policy and of the cascade on held-out seeds (each run's
mean 3D error from MuJoCo's true state over the final 75 % of the scenario's duration, as
mjlander.studies.metrics, and how it ended: evaluate); on a landing, the landings of the
policy and, for a residual, of the autopilot on the same seeds (evaluate_landing).

PPO's hyperparameters are Stable-Baselines3's defaults but those the command takes: n_steps
(the rollout per sub-environment) and batch_size (our defaults: 256 policy steps is 2.56 s of
flight per sub-environment and rollout at 100 Hz, 12.8 s at action_repeat 5), gamma (per
policy step: 0.99 looks about 1 s ahead at 100 Hz, 5 s at action_repeat 5) and the policy's
initial log standard deviation. The training episodes reset aligned
(MjlanderVectorEnv(aligned_resets=True)): without it the batch splits into batches of one as
early episodes fail. A curriculum may fly the training episodes on a changed scenario
(train_sc: e.g. a tighter divergence.max_error, so that a policy that drifts off ends early);
the evaluation flies the scenario as given.
"""

from __future__ import annotations

import csv
import json
import math
import time
from pathlib import Path

import numpy as np

from mjlander.config import Scenario

EVAL_SEED = 1_000_000   # held-out seeds start here (training episodes use seed + i + e n)


def _require():
    try:
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401
    except ImportError:
        from mjlander.config import ConfigError

        raise ConfigError("mjlander train: the training extra is not installed: pip install "
                          "'mjlander[train]' (stable-baselines3 and a CPU torch: pip install "
                          "torch --index-url https://download.pytorch.org/whl/cpu)") from None


def train(sc: Scenario, out: Path, *, timesteps: int, num_envs: int = 16, seed: int = 0,
          action: str = "attitude_offset", n_steps: int = 256, batch_size: int = 1024,
          eval_seeds: int = 4, normalize_obs: bool = True, gamma: float = 0.99,
          action_repeat: int = 1, log_std_init: float = 0.0, train_sc: Scenario | None = None,
          minutes: float | None = None, log=print) -> dict:
    """Train PPO on the scenario's environment (a landing or a path); returns the evaluation.
    timesteps counts the policy's steps (action_repeat control periods each). train_sc: the
    scenario the training episodes fly, if not sc (a curriculum's overrides: the evaluation
    always flies sc). minutes: a wall-clock budget for the learning (it stops at the first
    step past it; the evaluation follows)."""
    _require()
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from mjlander.envs.sb3 import vec_env
    from mjlander.tasks import is_landing

    landing = is_landing(sc)
    torch.set_num_threads(1)     # the batch has the cores; the small MLP does not need them
    out.mkdir(parents=True, exist_ok=True)
    venv = vec_env(num_envs, train_sc or sc, action, action_repeat=action_repeat,
                   aligned_resets=True)
    venv.seed(seed)
    venv = VecNormalize(VecMonitor(venv), norm_obs=normalize_obs, norm_reward=True, gamma=gamma)
    model = PPO("MlpPolicy", venv, seed=seed, n_steps=n_steps, batch_size=batch_size,
                gamma=gamma, policy_kwargs={"log_std_init": log_std_init}, device="cpu",
                verbose=0)
    model.set_logger(configure(str(out), ["csv"]))
    every = max(1, timesteps // (5 * num_envs))
    ckpt = CheckpointCallback(save_freq=every, save_path=str(out / "checkpoints"),
                              name_prefix="policy", save_vecnormalize=True)

    class WallClock(BaseCallback):
        def _on_training_start(self):
            self.t0 = time.perf_counter()

        def _on_step(self):
            return minutes is None or time.perf_counter() - self.t0 < 60.0 * minutes

    clock = WallClock()
    model.learn(total_timesteps=timesteps, callback=CallbackList([ckpt, clock]),
                progress_bar=False)
    learn_s = time.perf_counter() - clock.t0
    model.save(out / "policy.zip")
    venv.save(str(out / "vecnormalize.pkl"))
    venv.close()
    curve(out / "progress.csv", out / "learning_curve.png", title=sc.name)
    score = evaluate_landing if landing else evaluate
    result = score(sc, model, venv.obs_rms if normalize_obs else None, venv.clip_obs,
                   venv.epsilon, action, seeds=EVAL_SEED + np.arange(eval_seeds),
                   action_repeat=action_repeat)
    result.update(timesteps=int(model.num_timesteps), num_envs=num_envs, seed=seed,
                  n_steps=n_steps, batch_size=batch_size, normalize_obs=normalize_obs,
                  gamma=gamma, action_repeat=action_repeat, log_std_init=log_std_init,
                  learning_wall_s=learn_s)
    if train_sc is not None:
        result["trained_on"] = _diff(sc, train_sc)
    (out / "evaluation.json").write_text(json.dumps(result, indent=2))
    if landing:
        auto = result.get("autopilot")   # a residual's only
        log(f"trained {model.num_timesteps} steps; evaluation on {eval_seeds} held-out seeds: "
            f"the policy landed {result['policy']['landed']}"
            + (f", the autopilot {auto['landed']}" if auto else ""))
        return result
    med = result["mean_error_median"]
    casc = result["cascade"]["mean_error_median"]
    log(f"trained {model.num_timesteps} steps; evaluation on {eval_seeds} held-out seeds: "
        f"{result['completed']} of {eval_seeds} flew the whole duration"
        + (f", mean 3D error {med:.4f} m (median)" if med is not None else "")
        + (f"; the cascade {casc:.4f} m" if casc is not None else ""))
    return result


def _normalised(obs, obs_rms, clip_obs, epsilon):
    if obs_rms is None:
        return obs.astype(np.float32)
    return np.clip((obs - obs_rms.mean) / np.sqrt(obs_rms.var + epsilon), -clip_obs,
                   clip_obs).astype(np.float32)


def evaluate_landing(sc: Scenario, model, obs_rms, clip_obs: float, epsilon: float,
                     action: str, seeds, action_repeat: int = 1) -> dict:
    """The deterministic policy's landings on seeds (one batch, mjlander.envs.episodes), and,
    for a residual, the autopilot's on the same seeds (the residual's zeros: `mjlander land`
    bit for bit): for each, the landings within the success criteria (with a Wilson 95 %
    interval), the medians of the position error m, the sink rate normal to the deck m/s and
    the deck's roll at contact deg (over the runs that touched down), and the failures'
    reasons; every run's outcome under "per_run"."""
    from mjlander.envs.episodes import Episodes
    from mjlander.vehicle.model import for_scenario

    seeds = np.asarray(seeds, np.int64)
    plant = for_scenario(sc)

    def fly(policy) -> dict:
        ep = Episodes(sc, seeds, action, plant, action_repeat)
        while not ep.done.all():
            a = (np.zeros((len(seeds), 4)) if policy is None else
                 policy.predict(_normalised(ep.obs, obs_rms, clip_obs, epsilon),
                                deterministic=True)[0])
            ep.step(a)
        runs = [ep.report(i) for i in range(len(seeds))]
        ep.close()
        return summary(runs)

    out = {"scenario": sc.name, "seeds": seeds.tolist(), "policy": fly(model)}
    if action == "residual":
        out["autopilot"] = fly(None)
    return out


def summary(runs: list[dict]) -> dict:
    """Landing reports (Episodes.report) summarised as evaluate_landing says."""
    from collections import Counter

    from mjlander.studies.stats import distribution, wilson

    td = [r["touchdown"] for r in runs]
    ok = [bool(t.get("success")) for t in td]
    touched = [t for t in td if math.isfinite(t.get("first_contact_time") or math.nan)]

    def med(key):
        d = distribution(abs(t[key]) for t in touched if t.get(key) is not None)
        return d and d["median"]

    lo, hi = wilson(sum(ok), len(ok))
    return {"landed": int(sum(ok)), "runs": len(ok), "ci95": [lo, hi],
            "median_position_error": med("position_error"),
            "median_sink_rate": med("sink_rate_deck_normal"),
            "median_deck_roll_at_contact_deg": med("deck_roll_at_contact_deg"),
            "failures": dict(Counter(t.get("reason") or r["status"]
                                     for r, t, k in zip(runs, td, ok) if not k)),
            "per_run": [{"seed": r["seed"], "status": r["status"], "success": k,
                         "position_error": t.get("position_error"),
                         "sink_rate": t.get("sink_rate_deck_normal"),
                         "deck_roll_at_contact_deg": t.get("deck_roll_at_contact_deg")}
                        for r, t, k in zip(runs, td, ok)]}


def _diff(a, b, prefix="") -> dict:
    """The dotted keys whose values differ between two scenarios (frozen dataclasses)."""
    import dataclasses

    out = {}
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if dataclasses.is_dataclass(x) and dataclasses.is_dataclass(y):
            out.update(_diff(x, y, f"{prefix}{f.name}."))
        elif x != y:
            out[prefix + f.name] = y if isinstance(y, (int, float, str, bool)) else repr(y)
    return out


def evaluate(sc: Scenario, model, obs_rms, clip_obs: float, epsilon: float, action: str,
             seeds, action_repeat: int = 1) -> dict:
    """The deterministic policy on seeds (one batch), observations normalised as in training
    (frozen): each run's mean 3D error, m, from MuJoCo's state at every control period over
    the final 75 % of the duration (metrics.window_start_fraction), and its end. The policy
    acts every action_repeat periods (its action held between), as it was trained. Beside it,
    under "cascade", the same for the built-in cascade on the same seeds (its own demand fed
    back: `mjlander fly` bit for bit)."""
    seeds = np.asarray(seeds, np.int64)

    def policy(vec, obs, k):
        if k % action_repeat == 0:
            policy.act = model.predict(_normalised(obs, obs_rms, clip_obs, epsilon),
                                       deterministic=True)[0]
        return policy.act

    out = {"scenario": sc.name, "seeds": seeds.tolist()}
    out.update(_track(sc, seeds, action, policy))
    out["cascade"] = _track(sc, seeds, "thrust_attitude",
                            lambda vec, obs, k: vec.autopilot_action())
    return out


def _track(sc: Scenario, seeds, action: str, act) -> dict:
    """Each seed's mean 3D error as evaluate says, flown by act(vec, obs, k) -> actions."""
    from mjlander.envs.vector import MjlanderVectorEnv

    n = len(seeds)
    vec = MjlanderVectorEnv(n, scenario=sc, action=action)
    obs, _ = vec.reset(seed=seeds)
    dt = sc.simulation.control_period
    start = sc.metrics.window_start_fraction * sc.simulation.duration
    total, count = np.zeros(n), np.zeros(n)
    alive = np.ones(n, bool)
    status = [""] * n
    k = 0
    while alive.any():
        obs, _, te, tr, info = vec.step(act(vec, obs, k))
        k += 1
        err = np.linalg.norm(vec.true_error(), axis=1)
        window = alive & (k * dt >= start - 1e-9) & np.isfinite(err)
        total[window] += err[window]
        count[window] += 1
        for i in np.flatnonzero(alive & (te | tr)):
            alive[i] = False
            status[i] = str(info["status"][i])
    vec.close()
    errors = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    done = [s == "completed" for s in status]
    return {"status": status,
            "mean_error": [None if not math.isfinite(e) else float(e) for e in errors],
            "mean_error_median": float(np.median(errors)) if all(done) else None,
            "completed": int(sum(done))}   # the median only where every run flew the window


def curve(progress: Path, png: Path, title: str) -> None:
    """The mean episode return (Stable-Baselines3's rollout/ep_rew_mean, over its last 100
    episodes) against the timesteps, from progress.csv."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps, ret = [], []
    with open(progress, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("rollout/ep_rew_mean"):
                steps.append(float(row["time/total_timesteps"]))
                ret.append(float(row["rollout/ep_rew_mean"]))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(steps, ret, lw=1.5)
    ax.set_xlabel("timesteps (policy steps of all sub-environments)")
    ax.set_ylabel("mean episode return")
    ax.set_title(f"PPO on {title}")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
