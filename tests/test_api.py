"""The public API of ``import mjlander`` (its docstring's example), and that importing the package
loads neither MuJoCo nor numba (MUJOCO_GL must be settable after it)."""

import subprocess
import sys

import numpy as np

import mjlander


def test_every_public_name_resolves():
    for name in mjlander.__all__:
        assert getattr(mjlander, name) is not None, name
    assert set(mjlander.__all__) <= set(dir(mjlander))


def test_importing_the_package_loads_neither_mujoco_nor_numba():
    code = ("import sys, mjlander, mjlander.config; "
            "print(sorted(m for m in ('mujoco', 'numba') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]", out


def test_run_picks_the_task_and_flies_as_the_loop_does():
    from mjlander.tasks.path import run_flight

    sc = mjlander.override(mjlander.load_scenario("hover"), "simulation.duration", 1.0)
    result, task = mjlander.run(sc, seeds=[2, 3])
    assert type(task).__name__ == "PathTask"
    assert [s.name for s in result.status] == ["COMPLETED", "COMPLETED"]
    alone = run_flight(sc, [3]).recording
    np.testing.assert_array_equal(result.recording.qpos[:, 1], alone.qpos[:, 0])
    report = task.report(0, result.status[0], result.reason[0])
    assert report["success"] and report["status"] == "completed"
