"""Every class of bad input ends as one line on stderr, exit code 2, no traceback and nothing
written (mjlander.app.cli's promise), and the output policy: no folder or file overwritten by
accident, --force replacing only what mjlander wrote."""

import json
import signal

import numpy as np
import pytest

from mjlander import config
from mjlander.app.cli import main
from mjlander.core import interrupt
from mjlander.studies import executor


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A working folder with the files the bad inputs name; signal handlers restored after."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    (tmp_path / "bad.yaml").write_bytes(b"\xff\xfe name: x\n")
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "comment.yaml").write_text("# only a comment\n")
    hover = config.load_scenario("hover")
    for name, arrays in (("corrupt", None), ("foreign", {"a": np.zeros(3)})):
        d = tmp_path / name
        d.mkdir()
        (d / "config.yaml").write_text(config.dump_yaml(hover))
        if arrays is None:
            (d / "timeseries.npz").write_bytes(b"PK\x03\x04 not a zip at all")
        else:
            np.savez(d / "timeseries.npz", **arrays)
    monkeypatch.setattr(executor, "CONNECT_TIMEOUT", 1)
    saved = {s: signal.getsignal(s) for s in interrupt.SIGNALS}
    yield tmp_path
    for s, h in saved.items():
        signal.signal(s, h)
    interrupt.reset()


def _tree(root):
    return sorted((str(p.relative_to(root)), p.stat().st_size if p.is_file() else -1)
                  for p in root.rglob("*"))


BIG = "9" * 400
SHIP = ["montecarlo", "ship_landing", "--n", "2"]
CASES = [
    # output paths, checked before any simulation
    (["run", "hover", "--out", "/proc/x/y"], "--out /proc/x/y"),
    (["run", "hover", "--out", "afile"], "--out afile"),
    (["run", "hover", "--out", "afile/sub"], "--out afile/sub"),
    (["run", "hover", "--out", "full"], "--out full: folder is not empty"),
    (["land", "ship_landing", "--out", "full"], "--out full: folder is not empty"),
    (["run", "hover", "--plots", "afile"], "--plots afile"),
    (["run", "hover", "--video", "afile/v.mp4"], "--video afile/v.mp4"),
    (["run", "hover", "--video", "."], "--video .: is a folder"),
    (["run", "hover", "--video", "vid"], "--video vid: expected a file name ending .mp4"),
    (["run", "hover", "--video", "afile"], "--video afile"),
    (["tune", "hover", "--out", "afile/g.yaml"], "--out afile/g.yaml"),
    (["table4", "--out", "afile/t.md"], "--out afile/t.md"),
    (["reproduce", "--out", "full"], "--out full: folder is not empty"),
    (["montecarlo", "hover", "--n", "2", "--out", "full"], "--resume"),
    (["montecarlo", "hover", "--n", "2", "--out", "full", "--resume"], "--resume full"),
    # --set
    (["run", "hover", "--set", "wind.max=[1,"], "--set wind.max=[1,: malformed YAML"),
    (["run", "hover", "--set", "=5"], "empty key"),
    (["run", "hover", "--set", "wind.max"], "expected KEY=VALUE"),
    (["run", "hover", "--set", "nosuch.key=1"], "nosuch: unknown key"),
    (["run", "hover", "--set", "wind.max.x=1"], "wind.max: not a section"),
    # seeds
    (["run", "hover", "--seed", "-1"], "--seed"),
    (["run", "hover", "--seed", "1180591620717411303424"], "--seed"),
    (["land", "ship_landing", "--seed", "x"], "--seed"),
    (SHIP[:2] + ["--n", "3", "--seed", str(2**63 - 2)], "--seed"),
    # sizes
    (["run", "hover", "--set", f"vehicle.mass={BIG}"], "vehicle.mass [kg]: must be finite"),
    (["run", "hover", "--set", "simulation.duration=1.0e9"], "simulation.duration [s]"),
    (["sweep", "hover", "--grid", "sensors.rotation_cutoff=1:inf:1"], "--grid"),
    (["sweep", "hover", "--grid", "sensors.rotation_cutoff=1:1e12:1"], "at most 1,000,000"),
    (["sweep", "hover", "--grid", "sensors.rotation_cutoff=1:2:1", "--grid",
      "sensors.translation_cutoff=1:1000:0.001"], "--grid cells x --seeds: must be 1 to 1,000,000"),
    (["sweep", "hover", "--grid", "nosuch.key=1,2"], "nosuch: unknown key"),
    (["montecarlo", "hover", "--n", "1000000000"], "--n"),
    (["montecarlo", "hover", "--n", "0"], "--n"),
    (["montecarlo", "hover", "--n", "2", "--workers", "100000"], "--workers"),
    (["land", "ship_landing", "--set", "landing.max_go_arounds=1.0e+30"],
     "landing.max_go_arounds: expected an integer"),
    (["land", "ship_landing", "--set", f"landing.max_go_arounds={10**30}"],
     "landing.max_go_arounds"),
    (["envelope", "ship_landing"], "an envelope needs a ship on a steady course"),
    (["envelope", "ship_landing_envelope", "--speeds", "0:40:-5"], "--speeds"),
    (["envelope", "ship_landing_envelope", "--speeds", "0,70"], "wind.speed [m/s]"),
    (["envelope", "hover"], "an envelope needs a landing scenario"),
    (["land", "ship_landing_ss5", "--set", "landing.predictor=kalman"],
     "landing.predictor: must be one of sinusoid, ar, none"),
    (["land", "ship_landing_ss5", "--set", "landing.ar.window=1"], "landing.ar.window [s]"),
    (["land", "ship_landing_ss5", "--set", "landing.ar.sample_period=0.001"],
     "landing.ar.sample_period [s]"),
    # the ship at speed: its response is tabulated to 20 m/s; fins need a rolling deck
    (["land", "ship_landing_ss5", "--set", "ship.speed=25"], "ship.speed [m/s]"),
    (["montecarlo", "ship_landing_ss5", "--set", "randomize.ship_speed=[5,30]"],
     "randomize.ship_speed [m/s]"),
    (["land", "ship_landing", "--set", "ship.stabilisers={}"],
     "ship.stabilisers: fins need a ship in a spectral"),
    (["tune", "hover", "--candidates", "1000000"], "--candidates"),
    (["tune", "hover", "--duration", "nan"], "--duration"),
    # values MuJoCo refuses, caught with the key's name
    (["run", "hover", "--set", "vehicle.mass=1.0e-300"], "vehicle.mass [kg]"),
    (["run", "hover", "--set", "vehicle.inertia=[1.0e-12,1.0e-12,1.0e-12]"],
     "vehicle.inertia [kg m^2]"),
    (["run", "hover", "--set", "vehicle.inertia=[0.1,0.1,0.5]"], "vehicle.inertia [kg m^2]"),
    (["run", "hover", "--set", "vehicle.mass=1.0e9"], "vehicle.omega_max"),
    # implausible: a radius of gyration far beyond the airframe's span
    (["run", "hover", "--set", "vehicle.inertia=[1.0e9,1.0e9,1.0e9]"],
     "a radius of gyration of 3.16e+03 m"),
    # an override the scenario's task never reads: a ship for a reference path
    (["run", "hover", "--set", "ship.speed=5"], "--set ship.speed: hover has no ship section"),
    (["montecarlo", "hover", "--set", "landing.approach_speed=2"],
     "--set landing.approach_speed: hover has no landing section"),
    # files
    (["run", "bad.yaml"], "bad.yaml: not a UTF-8 text file"),
    (["run", "missing.yaml"], "missing.yaml"),
    (["render", "corrupt", "--video", "x.mp4"], "timeseries.npz: not a readable .npz"),
    (["render", "foreign", "--video", "x.mp4"], "timeseries.npz: not a mjlander recording"),
    (["render", "afile", "--video", "x.mp4"], "afile: not a folder"),
    (["run", "hover", "--video", "x.mp4", "--width", "100"], "--width [px]"),
    (["run", "hover", "--video", "x.mp4", "--fps", "nan"], "--fps"),
    (["run", "hover", "--video", "x.mp4", "--start", "inf"], "--start"),
    # cluster
    (SHIP + ["--scheduler", "tcp://127.0.0.1:1"], "--scheduler tcp://127.0.0.1:1"),
    # accepted but wrong before
    (["run", "empty.yaml"], "empty.yaml: empty scenario"),
    (["run", "comment.yaml"], "comment.yaml: empty scenario"),
    (["run", "hover", "--set", "simulation.duration=0.001"], "simulation.duration [s]"),
    (["land", "ship_landing", "--set", "simulation.flight_timestep=0.003"],
     "simulation.flight_timestep [s]"),
    (["land", "ship_landing", "--set", "simulation.flight_timestep=0.0005"],
     "simulation.flight_timestep [s]"),
    (["land", "ship_landing", "--set", "simulation.locked_timestep=0.003"],
     "simulation.locked_timestep [s]"),
    (["land", "ship_landing", "--set", "simulation.locked_timestep=0"],
     "simulation.locked_timestep [s]"),
    (["land", "ship_landing", "--set", "simulation.fine_height=0"],
     "simulation.fine_height [m]"),
    (SHIP + ["--set", "randomize.ship_speed=[-10,-5]"], "randomize.ship_speed [m/s]"),
    (SHIP + ["--set", "randomize.wave_frequency=[0,0]"], "randomize.wave_frequency"),
    (["tune", "hover", "--bandwidth", "z=-3"], "--bandwidth 'z=-3'"),
    (["tune", "hover", "--bandwidth", "z=1e6"], "--bandwidth 'z=1e6'"),
    (["land", "hover"], "needs 'ship' and 'landing'"),
]


@pytest.mark.parametrize("argv,needle", CASES, ids=[" ".join(c[0])[:60] for c in CASES])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(workdir, capsys, argv, needle):
    before = _tree(workdir)
    try:
        rc = main(argv)
    except SystemExit as e:   # argparse
        rc = e.code
    out, err = capsys.readouterr()
    assert rc == 2, (rc, out, err)
    assert "Traceback" not in out + err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("mjlander: error: "), err
    assert needle in lines[0], lines[0]
    assert _tree(workdir) == before


def test_a_key_of_a_section_the_scenario_leaves_out_starts_from_its_defaults():
    sc = config.override(config.load_scenario("hover"), "ship.speed", 5)
    assert sc.ship.speed == 5.0 and sc.ship.wave_frequency == config.Ship().wave_frequency


def test_yaml_numbers_without_a_dot_or_a_sign_are_numbers():
    assert config.yaml_load("[1e9, 1.0e-6, 2E+3, 7, 1_000]", "x") == [1e9, 1e-6, 2e3, 7, 1000]


def _run(argv, capsys):
    rc = main(argv)
    capsys.readouterr()
    return rc


def test_force_replaces_what_mjlander_wrote_and_keeps_the_rest(workdir, capsys):
    short = ["--set", "simulation.duration=0.2"]
    assert _run(["run", "hover", "--out", "d"] + short, capsys) == 0
    man = json.loads((workdir / "d" / "mjlander.json").read_text())
    assert man["complete"] and man["files"] == ["config.yaml", "results.json", "timeseries.npz"]
    assert _run(["run", "hover", "--out", "d"] + short, capsys) == 2   # not without --force
    # a stale output of another command, listed in the manifest, and a file of the user's
    (workdir / "d" / "touchdown.json").write_text("{}")
    man["files"].append("touchdown.json")
    (workdir / "d" / "mjlander.json").write_text(json.dumps(man))
    (workdir / "d" / "notes.txt").write_text("mine")
    assert _run(["run", "hover", "--out", "d", "--force"] + short, capsys) == 0
    names = sorted(p.name for p in (workdir / "d").iterdir())
    assert names == ["config.yaml", "mjlander.json", "notes.txt", "results.json",
                     "timeseries.npz"]
    # an existing file: refused, then replaced with --force
    (workdir / "t.md").write_text("old")
    assert _run(["table4", "--seeds", "1", "--out", "t.md"], capsys) == 2
    assert (workdir / "t.md").read_text() == "old"
