"""mjlander view: a scenario flown live in MuJoCo's passive viewer under Xvfb (the same loop as
mjlander land: it lands seed 3 the same way), a finished run replayed, and a one-line error
where there is no display."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from mjlander.app.cli import main

# -a takes the first free display from -n on; two xvfb-run started at once (the suite's two
# workers) both find the same one free and one of them hangs: each process starts its search
# from its own number
XVFB = ["xvfb-run", "-a", "-n", str(100 + 7 * (os.getpid() % 400)), "-s",
        "-screen 0 1280x720x24 +extension GLX +render"]
MJLANDER = str(Path(sys.executable).parent / "mjlander")


def _under_xvfb(args, timeout=180):
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run is not installed (scripts/setup.sh installs it)")
    env = {**os.environ, "LIBGL_ALWAYS_SOFTWARE": "1"}
    return subprocess.run(XVFB + [MJLANDER, "view"] + args, capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_without_a_display_view_says_so_in_one_line(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "ship_landing"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "needs a display" in err[0]


@pytest.mark.slow
def test_a_landing_flown_live_in_the_viewer_lands_as_mjlander_land_does(tmp_path):
    r = _under_xvfb(["ship_landing", "--seed", "3", "--speed", "200", "--seconds", "60"])
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Traceback" not in r.stderr
    out = r.stdout
    phases = [ln.split()[-1] for ln in out.splitlines() if ln.strip().endswith(
        ("approach", "align", "hold", "descend", "touchdown", "landed", "locked"))]
    assert phases == ["approach", "align", "hold", "descend", "touchdown", "landed", "locked"]
    from mjlander.config import load_scenario
    from mjlander.tasks.landing import run_landing

    res, task = run_landing(load_scenario("ship_landing"), [3], lean=True)
    sink = task.report(0, res.status[0], res.reason[0])["sink_rate_deck_normal"]
    assert f"first contact: sink along the normal {sink:.2f} m/s" in out   # as mjlander land's
    assert "landed - landed within the success criteria" in out


@pytest.mark.slow
def test_a_finished_run_replays_in_the_viewer_and_exits_cleanly(tmp_path):
    assert main(["run", "hover", "--out", str(tmp_path / "hover"), "--set",
                 "simulation.duration=2"]) == 0
    r = _under_xvfb([str(tmp_path / "hover"), "--speed", "4"], timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "replayed 201 of 201 recorded steps" in r.stdout
