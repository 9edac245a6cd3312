"""Watch a run in MuJoCo's passive viewer (`mjlander view`): a scenario flown live by the same
loop, kernels and task code as `mjlander run` and `mjlander land` (the viewer follows the
batch's first simulation from the loop's per-step callback), or a finished run replayed from its
recording.

The viewer needs a display (X11 or Wayland); without one the command says so in one line. On a
machine without a screen, `xvfb-run -a -s "-screen 0 1280x720x24 +extension GLX +render"` with
`LIBGL_ALWAYS_SOFTWARE=1` gives one (the test does that).
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from mjlander.config import ConfigError


class ViewerClosed(Exception):
    """The viewer's window was closed (or its time ran out): stop the run."""


def check_display() -> None:
    """A one-line error where no display exists."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise ConfigError("mjlander view needs a display (DISPLAY is not set); on a machine "
                          "without one, run it under xvfb-run")


class Pacer:
    """Real time times speed: sleeps until the wall clock catches up with sim time / speed;
    raises ViewerClosed when the window closes or seconds of wall time have passed."""

    def __init__(self, viewer, speed: float, seconds: float | None):
        self.viewer, self.speed, self.seconds = viewer, speed, seconds
        self.t0 = time.perf_counter()

    def __call__(self, t_sim: float) -> None:
        if not self.viewer.is_running():
            raise ViewerClosed
        wall = time.perf_counter() - self.t0
        if self.seconds is not None and wall >= self.seconds:
            raise ViewerClosed
        ahead = t_sim / self.speed - wall
        if ahead > 0:
            time.sleep(min(ahead, 0.1))


def _launch(model, data):
    import mujoco.viewer

    try:
        return mujoco.viewer.launch_passive(model, data, show_left_ui=False,
                                            show_right_ui=False)
    except Exception as e:   # no GL or display the viewer can use: one line
        raise ConfigError(f"mjlander view: the viewer could not open ({e})") from None


def _close(viewer) -> None:
    """Close the window and wait for the viewer's thread (exiting with it open crashes)."""
    viewer.close()
    deadline = time.perf_counter() + 5.0
    while viewer.is_running() and time.perf_counter() < deadline:
        time.sleep(0.02)
    time.sleep(0.5)     # the viewer's thread lets go of its window and GL context


def view_live(sc, seed: int, speed: float, seconds: float | None = None) -> dict:
    """Fly sc with seed live in the viewer; prints each phase and the touchdown as they happen.
    Returns {"status", "reason", "sim_time"}."""
    import mujoco

    from mjlander.sim.loop import BatchSim
    from mjlander.tasks import is_landing, task_for

    check_display()
    sim = BatchSim(sc, [seed])
    landing = is_landing(sc)
    task = task_for(sc, sim)
    m = sim.plant.model
    data = mujoco.MjData(m)
    viewer = _launch(m, data)
    pace = Pacer(viewer, speed, seconds)
    shown, touched = [0], [False]
    dt = sc.simulation.control_period

    def step(k: int, nsteps: int) -> None:
        data.qpos[:] = sim.qpos[0]
        data.qvel[:] = sim.qvel[0]
        mujoco.mj_forward(m, data)
        viewer.sync()
        if landing:
            log = task.phase_log[0]
            for name, t in log[shown[0]:]:
                print(f"  {t:8.2f} s  {name}", flush=True)
            shown[0] = len(log)
            first = task.monitor.first_contact[0] if task.monitor is not None else np.nan
            if np.isfinite(first) and not touched[0]:
                touched[0] = True
                print(f"  {first:8.2f} s  first contact: sink along the normal "
                      f"{task.monitor.sink_normal[0]:.2f} m/s", flush=True)
        pace(k * dt)

    try:
        res = sim.run(task, progress=step)
        out = {"status": res.status[0].name.lower(), "reason": str(res.reason[0]),
               "sim_time": float(res.recording.t[int(res.end_step[0])])}
    except ViewerClosed:
        out = {"status": "stopped", "reason": "the viewer was closed or its time ran out",
               "sim_time": None}
    finally:
        _close(viewer)
    return out


def view_replay(plant, series: dict, speed: float, seconds: float | None = None) -> int:
    """Replay a recording (a timeseries.npz read by mjlander.sim.recording.load_series) in the
    viewer; returns the frames shown."""
    import mujoco

    check_display()
    m = plant.model
    data = mujoco.MjData(m)
    viewer = _launch(m, data)
    pace = Pacer(viewer, speed, seconds)
    n = 0
    try:
        for k in range(len(series["t"])):
            data.qpos[:] = series["qpos"][k]
            mujoco.mj_forward(m, data)
            viewer.sync()
            n += 1
            pace(float(series["t"][k]))
    except ViewerClosed:
        pass
    finally:
        _close(viewer)
    return n
