"""Full-stack flights: determinism, batch equivalence, Table 4 scenarios, divergence handling."""

import json

import numpy as np
import pytest

from mjlander import config
from mjlander.app import cli
from mjlander.sim import loop
from mjlander.studies.metrics import tracking_metrics
from mjlander.tasks.path import PathTask, run_flight


def short(sc, duration=5.0):
    return sc.replace(simulation=config.Simulation(duration=duration))


@pytest.mark.slow
def test_same_seed_gives_identical_runs_and_other_seeds_differ(scenario_dir):
    sc = short(config.load_scenario(scenario_dir / "lissajous_wind.yaml"))
    a = run_flight(sc, [4]).recording
    b = run_flight(sc, [4]).recording
    c = run_flight(sc, [5]).recording
    for name, arr in a.arrays().items():
        np.testing.assert_array_equal(arr, b.arrays()[name], err_msg=name)
    assert not np.array_equal(a.pos, c.pos)


def test_simulation_in_a_batch_is_bit_identical_to_the_same_seed_alone(scenario_dir):
    sc = short(config.load_scenario(scenario_dir / "hover_wind.yaml"))
    batch = run_flight(sc, [3, 7, 11], nthread=2).recording
    alone = run_flight(sc, [7], nthread=1).recording
    for name, arr in alone.arrays().items():
        if arr.ndim == 1:
            continue
        np.testing.assert_array_equal(batch.arrays()[name][:, 1], arr[:, 0], err_msg=name)


PAPER = {"hover": 0.013, "hover_wind": 0.048, "lissajous": 0.022, "lissajous_wind": 0.077,
         "spiral": 0.053, "spiral_wind": 0.055}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(PAPER))
def test_table4_scenario_flies_120_s_without_diverging(scenario_dir, name):
    sc = config.load_scenario(scenario_dir / f"{name}.yaml")
    res = run_flight(sc, [0, 1])
    r = res.recording
    for i in range(2):
        assert res.status[i] == loop.ExitStatus.COMPLETED, res.reason[i]
        m = tracking_metrics(r.t, r.pos[:, i], r.pos_ref[:, i], sc.metrics)
        if name.startswith("hover"):
            # hover is close to the paper: 0.013 m (no wind) and 0.048 m (wind)
            assert m["mean_error"] < PAPER[name] + 0.01
            assert m["mean_error"] > 0.005   # noise and wind do reach the vehicle
        else:
            # the paper's gains lag a moving reference (README): bounded, not diverged
            assert m["mean_error"] < 0.3
        assert m["max_error"] < 1.0


def test_paper_per_motor_clip_tumbles_on_the_lissajous_where_desaturation_flies(scenario_dir):
    sc = short(config.load_scenario(scenario_dir / "lissajous.yaml"), 10.0)
    ok = run_flight(config.override(sc, "controller.mixer", "desaturate"), [0])
    bad = run_flight(config.override(sc, "controller.mixer", "clip"), [0])
    assert ok.status[0] == loop.ExitStatus.COMPLETED
    assert bad.status[0] == loop.ExitStatus.TUMBLED
    assert "tilt above 90 deg" in bad.reason[0]


def test_cli_run_writes_results_and_exits_1_on_divergence(tmp_path, scenario_dir, capsys):
    rc = cli.main(["run", str(scenario_dir / "lissajous.yaml"), "--mixer", "clip",
                   "--set", "simulation.duration=5", "--out", str(tmp_path), "--seed", "0"])
    assert rc == 1
    out = capsys.readouterr().out
    assert "tumbled" in out and "mean 3D error" not in out
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["status"] == "tumbled" and "metrics" not in res


def test_cli_run_writes_metrics_config_and_timeseries(tmp_path, scenario_dir, capsys):
    rc = cli.main(["run", str(scenario_dir / "hover.yaml"), "--set", "simulation.duration=4",
                   "--out", str(tmp_path), "--seed", "2"])
    assert rc == 0
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["status"] == "completed" and res["seed"] == 2
    assert set(res["metrics"]) >= {"mean_error", "max_error", "rms_error", "settle_time"}
    ts = np.load(tmp_path / "timeseries.npz")
    assert ts["pos"].shape == (401, 3) and ts["t"][-1] == pytest.approx(4.0)
    resolved = config.load_scenario(tmp_path / "config.yaml")
    assert resolved.simulation.duration == 4.0


def test_nan_state_is_reported_as_diverged(scenario_dir, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working directory
    sc = short(config.load_scenario(scenario_dir / "hover.yaml"), 1.0)
    sim = loop.BatchSim(sc, [0, 1])

    class Poison(PathTask):
        def before_step(self, t, s):
            if t > 0.5:
                s.qvel[1, 0] = np.nan

    res = sim.run(Poison(sc, 2))
    assert res.status[0] == loop.ExitStatus.COMPLETED
    assert res.status[1] in (loop.ExitStatus.DIVERGED, loop.ExitStatus.UNSTABLE)
