"""One batch of episodes stepped one control period at a time: the loop (BatchSim.episode) and
the task that `mjlander land` (ShipLanding) or `mjlander fly` (PathTask) runs, with the agent's
action in place of the cascade's position loops or of the whole cascade and allocation.

What an agent sees and does (the documented spaces, the reward) lives in mjlander.envs.spaces;
this module only drives the loop. A batch of n episodes starts together and every row ends on
its own (as in a Monte Carlo chunk); row i with seed s is bit-identical to an episode of seed s
alone, as every batch of the loop is.
"""

from __future__ import annotations

import numpy as np

from mjlander.config import Scenario
from mjlander.core.contract import ExitStatus
from mjlander.envs import spaces
from mjlander.sim.loop import BatchSim
from mjlander.tasks import is_landing, task_for
from mjlander.tasks.landing.phases import HOLD, TOUCHDOWN

# the statuses of an episode that ended by a time limit (gymnasium's truncated), and those
# still running
TRUNCATING = (ExitStatus.COMPLETED, ExitStatus.TIMED_OUT, ExitStatus.INTERRUPTED)


class Episodes:
    """n episodes of one scenario, started together, stepped one control period per step().

    Args:
      scenario: the validated scenario; a landing scenario (ship and landing sections) runs
        ShipLanding, any other its reference path (PathTask).
      seeds: one seed per episode, (n,).
      action: one of mjlander.envs.spaces.ACTIONS.
      plant: the scenario's compiled model (mjlander.vehicle.model.for_scenario), to build once for
        many batches.
      action_repeat: control periods one step() holds its action for (the rewards summed, the
        observation the last period's); 1: every period.
      pool: a mjlander.sim.pool.BatchPool of plant's model: the batch comes from it and goes
        back to it at close() (an environment's episodes reuse their batches).
    """

    def __init__(self, scenario: Scenario, seeds, action: str, plant=None,
                 action_repeat: int = 1, pool=None):
        self.repeat = int(action_repeat)   # checked by the environments (single._repeat)
        self.scenario, self.action = scenario, action
        self.seeds = np.atleast_1d(np.asarray(seeds, dtype=np.int64))
        self.n = len(self.seeds)
        nthread = 1 if self.n == 1 else None
        self._pool = pool
        self.sim = sim = BatchSim(scenario, self.seeds, nthread=nthread, plant=plant,
                                  batch=None if pool is None else pool.take(self.n, nthread))
        self.landing = is_landing(scenario)
        self.task = task_for(scenario, sim)
        self.space = spaces.Spaces(scenario, sim, self.landing, action)
        self._steps = sim.episode(self.task, lean=True)
        self._last = int(round(scenario.simulation.duration / sim.dt))
        self.view = next(self._steps)
        self.result = None                   # the BatchResult, once every episode has ended
        self.done = np.zeros(self.n, bool)   # ended and reported
        self.obs = self.space.observe(self.view, self.task)
        self._progress = self.space.progress(self.view, self.task)

    def autopilot_action(self) -> np.ndarray:
        """The cascade's own position loops' demand as a thrust_attitude action, (n, 4): flown
        through the environment it reproduces `mjlander land` (or `fly`)."""
        return self.space.normalise_demand(self.view.demand)

    def step(self, action: np.ndarray):
        """action_repeat control periods with action (n, action dim) in [-1, 1] (rows already
        ended are ignored). Returns (obs, reward, terminated, truncated, ended): (n, obs dim)
        and (n,) each; ended marks the rows that ended in this step, whose obs is their last
        period's and whose reward sums the periods up to their end."""
        action = np.clip(np.asarray(action, dtype=float).reshape(self.n, -1), -1.0, 1.0)
        if self.repeat == 1:
            return self._period(action)
        obs = None
        reward = np.zeros(self.n)
        terminated, truncated, ended = (np.zeros(self.n, bool) for _ in range(3))
        for _ in range(self.repeat):
            o, r, te, tr, e = self._period(action)
            obs = o.copy() if obs is None else np.where((~ended)[:, None], o, obs)
            reward += r
            terminated |= te
            truncated |= tr
            ended |= e
            if self.done.all():
                break
        self.obs = obs
        return obs, reward, terminated, truncated, ended

    def _period(self, action: np.ndarray):
        """One control period (step's returns for it)."""
        if self.action == "residual" and self.landing:   # the autopilot's alone till the hold
            action = np.where(self._correcting()[:, None], action, 0.0)
        over = self.space.override(action, self.view)
        if over.motors is not None:
            over.motor_rows = self._flying()
        if self.result is None:
            try:
                self.view = self._steps.send(over)
                if self.view.k == self._last:   # the duration is up: the loop's last record
                    self._steps.send(None)
            except StopIteration as stop:
                self.result = stop.value
        ended = self.sim.active == self.done   # not running, and not yet reported
        self.done |= ended
        self.obs = self.space.observe(self.view, self.task)
        progress = self.space.progress(self.view, self.task)
        # nothing for the rows that had ended before this step
        reward = np.where(self.done & ~ended, 0.0,
                          progress - self._progress - self.space.time_cost
                          + self.space.track_reward * np.exp(
                              progress / spaces.TRACK_SCALE))   # progress: -distance
        self._progress = progress
        terminated = np.zeros(self.n, bool)
        truncated = np.zeros(self.n, bool)
        for i in np.flatnonzero(ended):
            status = self.sim.status[i]
            if status in TRUNCATING:
                truncated[i] = True
            else:
                terminated[i] = True
                reward[i] += spaces.terminal_reward(status)
        return self.obs, reward, terminated, truncated, ended

    def report(self, i: int) -> dict:
        """Episode i's end: its status, reason and (a landing) the touchdown report."""
        status = self.sim.status[i]
        out = {"status": ExitStatus(status).name.lower(), "reason": str(self.sim.reason[i]),
               "seed": int(self.seeds[i]),
               "sim_time": float(self.sim.end_step[i] * self.sim.dt)}
        if self.landing:
            out["touchdown"] = self.task.report(i, status, self.sim.reason[i])
        return out

    def live_state(self, i: int) -> dict:
        """Episode i now, as a recording row's channels (mjlander.viz.render.LiveView.frame): t s,
        qpos, the air at the vehicle m/s, the setpoint m, the vehicle's position m and
        velocity m/s and, for a landing, the phase and the deck's position m, velocity m/s and
        yaw rad."""
        v, sim = self.view, self.sim
        st = {"t": v.t, "qpos": sim.qpos[i].copy(), "pos_ref": v.setpoint.pos[i].copy(),
              "wind": sim.air[i].copy(), "pos": v.pos[i].copy(), "vel": v.vel[i].copy()}
        if self.landing:
            d = self.task.deck.state()
            st.update(phase=int(self.task.phase[i]), deck_pos=d.pos[i].copy(),
                      deck_vel=d.vel[i].copy(), deck_yaw=float(d.yaw[i]))
        return st

    def close(self) -> None:
        """Stop the loop (the generator) if it is still running; the batch goes back to the
        pool (then nothing of this object may be read: its state arrays are the next
        episode's)."""
        self._steps.close()
        if self._pool is not None:
            self._pool.give(self.sim.batch)
            self._pool = None

    def _correcting(self) -> np.ndarray:
        """The rows a landing's residual corrects: from the hold over the spot until weight on
        gear (the approach is the autopilot's; mjlander.envs.spaces)."""
        return (self.task.phase >= HOLD) & (self.task.phase < TOUCHDOWN)

    def _flying(self) -> np.ndarray:
        """The rows the agent's motors command: all in a path task; a landing's until weight
        on gear (from then on the task's levelling and thrust cut act, as in mjlander land)."""
        if not self.landing:
            return np.ones(self.n, bool)
        return self.task.phase < TOUCHDOWN
