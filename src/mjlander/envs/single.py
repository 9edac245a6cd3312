"""MjlanderEnv: one mjlander episode as a gymnasium.Env (mjlander/ShipLanding-v0, Hover-v0)."""

from __future__ import annotations

import gymnasium
import numpy as np

from mjlander.envs import spaces
from mjlander.envs.episodes import Episodes
from mjlander.sim.pool import BatchPool
from mjlander.tasks import is_landing
from mjlander.vehicle.model import for_scenario


def load(scenario, sets=None):
    """A Scenario from a shipped name, a YAML path or a Scenario, with `--set`-style overrides
    {dotted key: value} (or "key=value" strings)."""
    from mjlander.config import Scenario, load_scenario
    from mjlander.config.load import override, yaml_load

    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    items = sets.items() if isinstance(sets, dict) else (
        (s.split("=", 1)[0], yaml_load(s.split("=", 1)[1], s)) for s in (sets or ()))
    for key, value in items:
        sc = override(sc, key, value)
    return sc


def boxes(sc, action: str) -> tuple[gymnasium.spaces.Box, gymnasium.spaces.Box]:
    """The observation and action spaces of one environment (mjlander.envs.spaces)."""
    landing = is_landing(sc)
    if action not in spaces.ACTIONS:
        raise ValueError(f"action: one of {', '.join(spaces.ACTIONS)}, got {action!r}")
    n_obs = spaces.LANDING_OBS if landing else spaces.HOVER_OBS
    n_act = spaces.action_dim(sc.vehicle, action)
    return (gymnasium.spaces.Box(-np.inf, np.inf, (n_obs,), np.float64),
            gymnasium.spaces.Box(-1.0, 1.0, (n_act,), np.float64))


def _repeat(action_repeat) -> int:
    if isinstance(action_repeat, bool) or int(action_repeat) != action_repeat \
            or action_repeat < 1:
        raise ValueError(f"action_repeat: control periods per step, an integer >= 1, got "
                         f"{action_repeat!r}")
    return int(action_repeat)


class MjlanderEnv(gymnasium.Env):
    """A scenario's episode, one control period (the scenario's, 10 ms) per step (or
    action_repeat of them).

    Episode e after reset(seed=s) flies the scenario's seed s + e (e = 0 for the reset with the
    seed, then one more per reset without one), so reset(seed=s) reproduces `mjlander land
    SCENARIO --seed s` bit for bit when the autopilot's action is fed back
    (autopilot_action()). info at the end: the status, reason and, on a landing, the
    touchdown report.

    Args:
      scenario: a shipped scenario's name, a YAML path or a Scenario.
      action: "thrust_attitude" or "motors" (mjlander.envs.spaces).
      set: overrides, {dotted key: value} or ["key=value", ...] as `--set`.
      render_mode: None, or "rgb_array": render() returns the present instant as the video
        draws it (mjlander.viz.render.LiveView: the camera, the moving sea, the overlay), an
        (height, width, 3) uint8 array; rendering only reads the state. MUJOCO_GL must be set
        before mujoco is first imported (importing mjlander.envs first sets it).
      width, height: pixels of render()'s frames.
      camera: "chase" or "wide".
      action_repeat: control periods each step holds its action for (rewards summed; 1: a
        step is one control period). A policy at 20 Hz on the 100 Hz loop: 5.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, scenario="ship_landing", action: str = "thrust_attitude", set=None,
                 render_mode=None, width: int = 640, height: int = 360, camera: str = "chase",
                 action_repeat: int = 1):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode: None or one of {self.metadata['render_modes']}, "
                             f"got {render_mode!r}")
        self.render_mode = render_mode
        self.scenario = load(scenario, set)
        self.action = action
        self.action_repeat = _repeat(action_repeat)
        self._plant = for_scenario(self.scenario)   # compiled once, for every episode
        self._pool = BatchPool(self._plant.model, keep=1)   # and its batch reused
        self.observation_space, self.action_space = boxes(self.scenario, action)
        self._base: int | None = None
        self._count = 0
        self._episodes: Episodes | None = None
        self._frame_size, self._camera, self._view = (width, height), camera, None
        # one frame per step plays in real time
        self.metadata = dict(self.metadata, render_fps=round(
            1.0 / (self.scenario.simulation.control_period * self.action_repeat)))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._base, self._count = int(seed), 0
        elif self._base is None:
            self._base, self._count = int(self.np_random.integers(2 ** 31)), 0
        else:
            self._count += 1
        if self._episodes is not None:
            self._episodes.close()
        s = self._base + self._count
        self._episodes = Episodes(self.scenario, [s], self.action, self._plant,
                                  self.action_repeat, self._pool)
        if self._view is not None:   # a new episode: a new camera, the new seed's sea
            self._view.close()
            self._view = None
        return self._episodes.obs[0].copy(), {"seed": s}

    def render(self):
        """The present instant as an RGB frame (render_mode "rgb_array"); None without a
        render_mode."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode: make the environment with "
                                  "render_mode='rgb_array'")
            return None
        if self._episodes is None:
            raise gymnasium.error.ResetNeeded("render() before reset()")
        if self._view is None:
            from mjlander.viz.render import LiveView

            sea = None
            if self._episodes.landing:
                from mjlander.viz.sea_surface import SeaSurface

                sea = SeaSurface(self.scenario, int(self._episodes.seeds[0]))
            w, h = self._frame_size
            self._view = LiveView(self._plant, w, h, self._camera, sea)
        return self._view.frame(self._episodes.live_state(0))

    def step(self, action):
        ep = self._episodes
        obs, reward, terminated, truncated, ended = ep.step(np.asarray(action)[None])
        info = ep.report(0) if ended[0] else {}
        return obs[0].copy(), float(reward[0]), bool(terminated[0]), bool(truncated[0]), info

    def autopilot_action(self) -> np.ndarray:
        """The cascade's position loops' demand now, as a thrust_attitude action (4,)."""
        return self._episodes.autopilot_action()[0]

    def close(self):
        if self._episodes is not None:
            self._episodes.close()
            self._episodes = None
        if self._view is not None:
            self._view.close()
            self._view = None
