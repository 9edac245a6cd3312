"""PPO on mjlander's environments with Stable-Baselines3 (``mjlander train``; the training extra,
``pip install 'mjlander[train]'``).

The policy flies the environment's actions (mjlander.envs.spaces: thrust_attitude by default)
on MjlanderVectorEnv's batch through mjlander.envs.sb3's VecEnv, with Stable-Baselines3's own
VecMonitor (episode returns and lengths) and VecNormalize (running mean and variance of the
observations and of the discounted return; saved beside the policy, and applied, frozen, when
it is evaluated). Seeded: the same seed, timesteps and options give the same policy on the same
machine (Stable-Baselines3 seeds torch, numpy and the environment; torch on the CPU).

Writes into the output folder: progress.csv (Stable-Baselines3's logger), checkpoints/ (the
policy and the normaliser every fifth of the run), policy.zip and vecnormalize.pkl (the end),
learning_curve.png (the mean episode return over the timesteps) and evaluation.json (the Table
4 metric of the deterministic policy on held-out seeds: each run's mean 3D error from MuJoCo's
true state over the final 75 % of the scenario's duration, as mjlander.studies.metrics, and how
it ended).

PPO's hyperparameters are Stable-Baselines3's defaults but n_steps (the rollout per
sub-environment) and batch_size, which the command takes (our defaults, sized for a 100 Hz
control step: 256 steps is 2.56 s of flight per sub-environment and rollout).
"""

from __future__ import annotations

import csv
import json
import math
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
          eval_seeds: int = 4, normalize_obs: bool = True, log=print) -> dict:
    """Train PPO on the scenario's environment (a landing or a path); returns the evaluation."""
    _require()
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CheckpointCallback
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from mjlander.envs.sb3 import vec_env

    torch.set_num_threads(1)     # the batch has the cores; the small MLP does not need them
    out.mkdir(parents=True, exist_ok=True)
    venv = vec_env(num_envs, sc, action)
    venv.seed(seed)
    venv = VecNormalize(VecMonitor(venv), norm_obs=normalize_obs, norm_reward=True)
    model = PPO("MlpPolicy", venv, seed=seed, n_steps=n_steps, batch_size=batch_size,
                device="cpu", verbose=0)
    model.set_logger(configure(str(out), ["csv"]))
    every = max(1, timesteps // (5 * num_envs))
    ckpt = CheckpointCallback(save_freq=every, save_path=str(out / "checkpoints"),
                              name_prefix="policy", save_vecnormalize=True)
    model.learn(total_timesteps=timesteps, callback=ckpt, progress_bar=False)
    model.save(out / "policy.zip")
    venv.save(str(out / "vecnormalize.pkl"))
    venv.close()
    curve(out / "progress.csv", out / "learning_curve.png", title=sc.name)
    result = evaluate(sc, model, venv.obs_rms if normalize_obs else None, venv.clip_obs,
                      venv.epsilon, action, seeds=EVAL_SEED + np.arange(eval_seeds))
    result.update(timesteps=int(model.num_timesteps), num_envs=num_envs, seed=seed,
                  n_steps=n_steps, batch_size=batch_size, normalize_obs=normalize_obs)
    (out / "evaluation.json").write_text(json.dumps(result, indent=2))
    med = result["mean_error_median"]
    log(f"trained {model.num_timesteps} steps; evaluation on {eval_seeds} held-out seeds: "
        f"{result['completed']} of {eval_seeds} flew the whole duration"
        + (f", mean 3D error {med:.4f} m (median)" if med is not None else ""))
    return result


def evaluate(sc: Scenario, model, obs_rms, clip_obs: float, epsilon: float, action: str,
             seeds) -> dict:
    """The deterministic policy on seeds (one batch), observations normalised as in training
    (frozen): each run's mean 3D error, m, from MuJoCo's state over the final 75 % of the
    duration (metrics.window_start_fraction), and its end."""
    from mjlander.envs.vector import MjlanderVectorEnv

    seeds = np.asarray(seeds, np.int64)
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
        norm = obs if obs_rms is None else \
            np.clip((obs - obs_rms.mean) / np.sqrt(obs_rms.var + epsilon), -clip_obs, clip_obs)
        act, _ = model.predict(norm.astype(np.float32), deterministic=True)
        obs, _, te, tr, info = vec.step(act)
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
    return {"scenario": sc.name, "seeds": seeds.tolist(), "status": status,
            "mean_error": [None if not math.isfinite(e) else float(e) for e in errors],
            "mean_error_median": float(np.median(errors)) if np.all(np.isfinite(errors))
            else None,   # a run that did not fly the window
            "completed": int(sum(done))}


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
    ax.set_xlabel("timesteps (control steps of all sub-environments)")
    ax.set_ylabel("mean episode return")
    ax.set_title(f"PPO on {title}")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
