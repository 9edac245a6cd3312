"""Batched runs: randomised scenarios, Monte Carlo, sweeps, the Dask executor."""

import json

import numpy as np
import pytest

from mjlander import config
from mjlander.sim import loop
from mjlander.sim.recording import Recording
from mjlander.sim.variation import draw
from mjlander.studies import montecarlo, records, stats, sweep
from mjlander.studies.executor import (
    DaskExecutor,
    LocalExecutor,
    auto_chunk,
    chunk_payloads,
    run_chunk,
)
from mjlander.studies.metrics import final_error
from mjlander.tasks.landing import run_landing
from mjlander.tasks.path import run_flight


@pytest.fixture(scope="module")
def near_ship():
    """The Table 5 landing with the ship starting close by, so a landing takes ~40 s."""
    from tests.conftest import SCENARIOS

    sc = config.load_scenario(SCENARIOS / "ship_landing.yaml")
    sc = config.override(sc, "ship.start", [30.0, 10.0])
    return config.override(sc, "simulation.duration", 120.0)


def test_randomised_parameters_depend_only_on_each_seed(scenario_dir):
    sc = config.load_scenario(scenario_dir / "ship_landing_random.yaml")
    alone = draw(sc, [5])
    batch = draw(sc, [1, 5, 9])
    assert alone.keys == batch.keys and "ship.speed" in batch.keys
    for k, v in alone.items():
        assert v[0] == batch.of(k)[1], k
    assert 10.0 <= batch.ship_speed.min() and batch.ship_speed.max() <= 18.0
    assert len(set(batch.ship_heading_deg)) == 3
    assert np.all(batch.wind_min <= batch.wind_max)


def test_per_simulation_values_are_typed_records_named_after_their_keys():
    from mjlander.sim.variation import VARIATION, VECTOR_KEYS

    sc = config.load_scenario("ship_landing")
    v = draw(sc, [0, 1], {"sensors.translation_cutoff": [7.0, 9.0]})
    assert v.rows.dtype == VARIATION and len(v) == 2
    assert v.translation_cutoff.tolist() == [7.0, 9.0]            # the sweep's
    assert v.ship_speed.tolist() == [sc.ship.speed] * 2           # the scenario's
    assert {f for f, _ in VECTOR_KEYS.values()} == set(VARIATION.names)
    # a path scenario has no ship: its ship fields are NaN and not among its keys
    hover = draw(config.load_scenario("hover"), [0])
    assert "ship.speed" not in hover.keys and np.isnan(hover.ship_speed[0])
    with pytest.raises(config.ConfigError, match="cannot vary per simulation"):
        draw(sc, [0], {"vehicle.mass": [1.0]})


def test_a_chunk_is_at_most_about_a_minute_of_work_by_the_scenarios_duration():
    from mjlander.studies.executor import CHUNK_WORK, SIM_COST

    # 600 s landings (the Table 5 scenario's duration, an upper bound of a landing's): 100
    assert auto_chunk(100_000, 2, 600.0) == int(CHUNK_WORK / (600.0 * SIM_COST)) == 100
    assert auto_chunk(1000, 2, 60.0) == 125          # short runs: four chunks per worker
    assert auto_chunk(10, 1, 1e6) == 1


def test_the_memory_check_counts_the_tasks_records(tmp_path, monkeypatch, capsys):
    from mjlander.app.cli import main
    from mjlander.sim.recording import Recording
    from mjlander.tasks import record_nbytes

    sc = config.load_scenario("ship_landing")
    rows = int(round(sc.simulation.duration / sc.simulation.control_period)) + 1
    rec = Recording.nbytes(rows, 64, 0, 0, lean=True)
    task = record_nbytes(sc, rows, 64, lean=True)
    assert task > 0.5 * rec      # the landing's contact force and target: not a rounding error
    # a limit the recording alone would pass, the recording and the task's records do not
    monkeypatch.setenv("MJLANDER_MAX_MEMORY", str(2 * rec + task))
    assert main(["montecarlo", "ship_landing", "--n", "64", "--chunk", "64",
                 "--out", str(tmp_path / "mc")]) == 2
    assert "need" in capsys.readouterr().err and not (tmp_path / "mc").exists()
    # the loop's own check, before it allocates
    from mjlander.tasks.landing.task import ShipLanding

    sim = loop.BatchSim(sc, range(4))
    need = Recording.nbytes(rows, 4, sim.plant.model.nq, sim.plant.model.nv, lean=True)
    monkeypatch.setenv("MJLANDER_MAX_MEMORY", str(need + 1))
    with pytest.raises(config.ConfigError, match="need"):
        sim.run(ShipLanding(sc, sim.seeds, sim.variation), lean=True)


def test_auto_chunk_gives_each_worker_about_four_batches_of_at_most_256():
    assert auto_chunk(1000, 2) == 125 and auto_chunk(2025, 2) == 254
    assert auto_chunk(100_000, 2) == 256 and auto_chunk(10, 4) == 1 and auto_chunk(3, 0) == 1


def test_wilson_interval():
    lo, hi = stats.wilson(990, 1000)
    assert lo == pytest.approx(0.9817, abs=1e-3) and hi == pytest.approx(0.9946, abs=1e-3)
    assert stats.wilson(0, 0) == (0.0, 1.0)


@pytest.mark.slow
def test_monte_carlo_run_equals_the_same_seed_alone(tmp_path, near_ship):
    s = montecarlo.monte_carlo(near_ship, 3, 7, tmp_path, executor=LocalExecutor(1), chunk=2,
                               progress=False)
    assert s["runs"] == 3 and s["successes"] == 3
    res, task = run_landing(near_ship, [8])
    alone = task.report(0, res.status[0], res.reason[0])
    rows = list(__import__("csv").DictReader(open(tmp_path / "runs.csv")))
    row = next(r for r in rows if r["seed"] == "8")
    assert float(row["position_error"]) == alone["position_error"]
    assert float(row["relative_vertical_speed"]) == alone["relative_vertical_speed"]
    # the chunks record lean; Figure 12's error equals the one from the full recording,
    # recomputed here by hand: against the true spot (the ship model's) and the planned height,
    # over the final 10 % of the time up to first contact
    rec, end = res.recording, int(res.end_step[0])
    t, pos, target = rec.t[:end + 1], rec.pos[:end + 1, 0], rec.extra["target"][:end + 1, 0]
    deck = rec.extra["deck_pos"][:end + 1, 0]
    assert np.array_equal(target[:-1, :2], deck[:-1, :2])   # the last row: after_step never ran
    phase = rec.extra["phase"][:end, 0]
    hold = near_ship.ship.deck_height + near_ship.landing.holding_altitude
    assert np.all(target[:end][phase <= 2, 2] == hold)     # approach, align, hold: hold height
    contact = alone["first_contact_time"]
    w = (t >= 0.9 * contact - 1e-9) & (t <= contact + 1e-9)
    by_hand = np.mean(np.sqrt(((pos[w] - target[w]) ** 2).sum(axis=1)))
    assert float(row["mean_error_final10"]) == pytest.approx(by_hand, rel=1e-12)
    # and the controller's own lagged reference, kept beside it, is another number
    assert float(row["mean_error_final10_ref"]) == final_error(t, pos, rec.pos_ref[:end + 1, 0])
    assert float(row["mean_error_final10_ref"]) > 2 * float(row["mean_error_final10"])
    assert (tmp_path / "histograms.png").stat().st_size > 5000


def test_lean_recording_keeps_the_path_bit_identical_in_a_fifth_of_the_memory(scenario_dir):
    sc = config.load_scenario(scenario_dir / "lissajous_wind.yaml")
    sc = config.override(sc, "simulation.duration", 3.0)
    full, lean = run_flight(sc, [0, 1]), run_flight(sc, [0, 1], lean=True)
    a, b = full.recording.arrays(), lean.recording.arrays()
    for k in Recording.LEAN:
        assert np.array_equal(a[k], b[k]), k
    assert lean.recording.qpos.shape == (0, 2, full.recording.qpos.shape[2])
    assert sum(v.nbytes for v in b.values()) < 0.2 * sum(v.nbytes for v in a.values())


@pytest.mark.slow
def test_dask_local_cluster_gives_the_local_results(near_ship):
    from dask.distributed import Client, LocalCluster

    payloads = chunk_payloads(near_ship, [3, 4], None, 1)
    local = sorted((r for recs in LocalExecutor(1).map(run_chunk, payloads) for r in recs),
                   key=lambda r: r["seed"])
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        remote = sorted((r for recs in DaskExecutor(client).map(run_chunk, payloads)
                         for r in recs), key=lambda r: r["seed"])
    for a, b in zip(local, remote):
        a.pop("chunk_wall_time"), b.pop("chunk_wall_time")
        assert a == b


def test_sweep_over_filter_cutoffs_batched_equals_per_cell(tmp_path, scenario_dir):
    sc = config.load_scenario(scenario_dir / "hover_wind.yaml")
    sc = config.override(sc, "simulation.duration", 5.0)
    grid = [("sensors.translation_cutoff", np.array([5.0, 13.0])),
            ("sensors.rotation_cutoff", np.array([31.0]))]
    r = sweep.sweep(sc, grid, 2, 0, tmp_path / "a", executor=LocalExecutor(1), chunk=8,
                         progress=False)
    assert r["cells"] == 2 and r["runs"] == 4
    assert "best_touchdown" not in r     # no landings, no touchdown score
    assert (tmp_path / "a" / "sweep.png").stat().st_size > 5000
    # the same cells flown one scenario at a time
    for v in (5.0, 13.0):
        one = config.override(sc, "sensors.translation_cutoff", v)
        recs = run_chunk(chunk_payloads(one, [0, 1], None, 2)[0])
        rows = list(__import__("csv").DictReader(open(tmp_path / "a" / "runs.csv")))
        mine = [float(x["mean_error_final10"]) for x in rows
                if float(x["sensors.translation_cutoff"]) == v]
        assert mine == [x["mean_error_final10"] for x in recs]


def test_sweep_summary_scores_cells_and_picks_the_best(tmp_path):
    # a 2 x 2 grid, 2 seeds a cell: cell 0 lands but lags (high final-10 % error), cell 1 has
    # the lowest final-10 % error, cell 2 the lowest touchdown error, cell 3 one failed run
    grids = [("sensors.translation_cutoff", np.array([5.0, 13.0])),
             ("sensors.rotation_cutoff", np.array([31.0, 61.0]))]
    per_cell = [(1.0, 0.10, True), (0.2, 0.40, True), (0.5, 0.05, True), (0.3, 0.01, None)]
    recs = []
    for c, (err, td, ok) in enumerate(per_cell):
        for j in range(2):
            success = ok if ok is not None else j == 0
            recs.append({"index": 2 * c + j, "mean_error_final10": err + 0.01 * j,
                         "success": success, "position_error": td if success else 0.9,
                         "time_to_land": 133.0 if success else None})
    r = sweep.summarize_sweep(recs, grids, 2, 600.0, tmp_path, "synthetic")
    assert r["best"] == {"sensors.translation_cutoff": 5.0, "sensors.rotation_cutoff": 61.0,
                         "mean_error_final10": pytest.approx(0.205), "time_to_land": 133.0}
    assert r["best_touchdown"]["sensors.translation_cutoff"] == 13.0
    assert r["best_touchdown"]["sensors.rotation_cutoff"] == 31.0
    assert r["best_touchdown"]["position_error"] == pytest.approx(0.05)
    assert r["landed_cells"] == 3
    saved = json.loads((tmp_path / "sweep.json").read_text())
    assert saved == r
    assert (tmp_path / "sweep.png").stat().st_size > 5000


def test_grid_parsing_and_errors():
    k, v = sweep.parse_grid("sensors.translation_cutoff=1:90:2")
    assert k == "sensors.translation_cutoff" and len(v) == 45 and v[-1] == 89.0
    with pytest.raises(config.ConfigError, match="bad range"):
        sweep.parse_grid("x=5:1:1")
    with pytest.raises(config.ConfigError, match="must be > 0"):
        draw(config.Scenario(), [0], {"sensors.rotation_cutoff": [0.0]})


def test_a_sweep_cells_figure12_metric_recomputed_by_hand_from_the_time_series(tmp_path,
                                                                                near_ship):
    from mjlander.studies.paper.figure12 import figure12_markdown

    grids = [("sensors.translation_cutoff", np.array([13.0, 31.0])),
             ("sensors.rotation_cutoff", np.array([31.0]))]
    sweep.sweep(near_ship, grids, 1, 5, tmp_path, executor=LocalExecutor(1), progress=False)
    rows = records.read_csv(tmp_path / "runs.csv")
    row = next(r for r in rows if r["sensors.translation_cutoff"] == 31.0)
    # the same cell and seed flown alone with a full recording; the metric by hand: the true
    # spot from the deck's own track, the planned height, the window up to first contact
    sc = config.override(near_ship, "sensors.translation_cutoff", 31.0)
    res, task = run_landing(sc, [5])
    rep = task.report(0, res.status[0], res.reason[0])
    s = res.recording.select(0, int(res.end_step[0]))
    target = np.column_stack([s["deck_pos"][:, :2], s["target"][:, 2]])
    contact = rep["first_contact_time"]
    w = (s["t"] >= 0.9 * contact - 1e-9) & (s["t"] <= contact + 1e-9)
    w[-1] = False   # the deck's track has no last row (after_step never ran for it)
    err = np.linalg.norm(s["pos"][w] - target[w], axis=1).mean()
    assert row["mean_error_final10"] == pytest.approx(err, rel=1e-12)
    text = figure12_markdown(tmp_path)
    assert "2 cells" in text and "13 / 31 rad/s" in text


@pytest.mark.slow
def test_a_failed_monte_carlo_seed_reruns_alone_with_the_studys_options(tmp_path, capsys):
    # the rerun line a Monte Carlo prints for a failure carries its --set options, and flying it
    # gives the row's landing again
    import shlex

    from mjlander.app.cli import main

    sets = ["ship.start=[30.0, 10.0]", "simulation.duration=120",
            "landing.success.max_position_error=0.001"]
    argv = ["montecarlo", "ship_landing", "--n", "1", "--seed", "4", "--workers", "1",
            "--out", str(tmp_path / "mc")]
    for kv in sets:
        argv += ["--set", kv]
    assert main(argv) == 0
    out = capsys.readouterr().out
    line = next(ln.strip() for ln in out.splitlines() if ln.strip().startswith("rerun:"))
    cmd = shlex.split(line[len("rerun:"):])
    assert cmd[:2] == ["mjlander", "land"] and all(kv in cmd for kv in sets)
    video = cmd.index("--video")
    cmd = cmd[1:video] + cmd[video + 2:] + ["--out", str(tmp_path / "alone")]
    assert main(cmd) == 1                                    # it fails again, alone
    row = records.read_csv(tmp_path / "mc" / "runs.csv")[0]
    alone = json.loads((tmp_path / "alone" / "touchdown.json").read_text())
    assert alone["position_error"] == row["position_error"]
    assert alone["reason"] == row["reason"]
