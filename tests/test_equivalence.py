"""mjlander.studies.equivalence: two studies' outcomes and distributions compared (the faster
physics setting against the reference)."""

import numpy as np
import pytest

pytest.importorskip("scipy")

from mjlander.app.cli import main  # noqa: E402
from mjlander.studies.equivalence import compare, table  # noqa: E402
from mjlander.studies.records import write_csv


def _rows(errors, success):
    return [{"index": i, "seed": i, "success": s, "position_error": e,
             "relative_vertical_speed": 1.0 + e}
            for i, (e, s) in enumerate(zip(errors, success))]


def test_the_same_study_is_equivalent_and_a_shifted_one_is_not():
    rng = np.random.default_rng(0)
    e = rng.normal(0.09, 0.02, 200)
    ok = [True] * 200
    same = compare(_rows(e, ok), _rows(e, ok))
    assert same["same_outcome"] == 200 and same["success"] == [200, 200]
    assert all(f["ks_p"] == 1.0 for f in same["figures"])
    shifted = compare(_rows(e, ok), _rows(e + 0.01, ok[:-1] + [False]))
    err = next(f for f in shifted["figures"] if f["key"] == "position_error")
    assert err["ks_p"] < 0.05 and err["median"][1] - err["median"][0] == pytest.approx(0.01)
    assert shifted["same_outcome"] == 199 and "199 of 200" in table(shifted)
    with pytest.raises(ValueError, match="different seeds"):
        compare(_rows(e, ok), _rows(e, ok)[::-1])


def test_mjlander_compare_names_a_folder_without_runs_in_one_line(tmp_path, capsys):
    write_csv(tmp_path / "ref" / "runs.csv", _rows([0.1, 0.2], [True, True]))
    (tmp_path / "new").mkdir()
    assert main(["compare", str(tmp_path / "ref"), str(tmp_path / "new")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "NEW" in err[0] and "no runs.csv" in err[0], err


def test_mjlander_compare_tells_studies_of_different_seeds_apart(tmp_path, capsys):
    write_csv(tmp_path / "ref" / "runs.csv", _rows([0.1, 0.2], [True, True]))
    other = [dict(r, seed=r["seed"] + 10) for r in _rows([0.1, 0.2], [True, True])]
    write_csv(tmp_path / "new" / "runs.csv", other)
    assert main(["compare", str(tmp_path / "ref"), str(tmp_path / "new")]) == 2
    assert "different seeds" in capsys.readouterr().err


def test_mjlander_compare_writes_the_table_it_prints(tmp_path, capsys):
    rows = _rows(np.linspace(0.05, 0.15, 20), [True] * 20)
    for name in ("ref", "new"):
        write_csv(tmp_path / name / "runs.csv", rows)
    out = tmp_path / "same.md"
    assert main(["compare", str(tmp_path / "ref"), str(tmp_path / "new"), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert out.read_text() == printed and "the same outcome on 20 of 20 seeds" in printed


def test_the_verdict_names_each_criterion_a_study_misses():
    from mjlander.studies.equivalence import verdict

    rng = np.random.default_rng(1)
    e = rng.normal(0.09, 0.02, 200)
    ok = [True] * 200
    assert verdict(compare(_rows(e, ok), _rows(e, ok))) == []
    # 1.5 mm in the median and 1.5 mm/s in the sink rate: inside the tolerances, and the KS
    # test cannot tell 200 draws apart
    assert verdict(compare(_rows(e, ok), _rows(e + 0.0015, ok))) == []
    fails = verdict(compare(_rows(e, ok), _rows(e + 0.01, ok[:-1] + [False])))
    text = " | ".join(fails)
    assert "outcome differs on 1 of 200 seeds" in text
    assert "touchdown error, m: KS p" in text and "median moved +0.0100" in text
    assert "sink rate, m/s: median moved" in text   # sink = 1 + error in _rows


def test_mjlander_equivalence_flies_both_sides_and_judges_them(tmp_path):
    import json
    import os
    import subprocess
    import sys

    out = tmp_path / "eq"
    short = "simulation.duration=1.0"   # no landing: the outcome (timed out) alone
    # as a user runs it, on two worker processes (chunks of one): a worker imports the main
    # module, which must not run the command again
    run = subprocess.run(
        [sys.executable, "-m", "mjlander.equivalence", "--scenarios", "ship_landing", "--n", "2",
         "--chunk", "1", "--workers", "2", "--out", str(out), "--set", short,
         "--reference-set", short, "--reference-set", "simulation.flight_timestep=0.001"],
        capture_output=True, text=True, env=dict(os.environ, MUJOCO_GL="osmesa"), timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    doc = json.loads((out / "equivalence.json").read_text())
    assert doc["verdicts"] == {"ship_landing": []} and doc["n"] == 2
    assert doc["results"]["ship_landing"]["same_outcome"] == 2
    for side in ("reference", "new"):
        assert (out / "ship_landing" / side / "runs.csv").is_file()
    assert "## ship_landing: equivalent" in (out / "equivalence.md").read_text()


def test_mjlander_equivalence_refuses_bad_input_before_flying(tmp_path, capsys):
    for argv, says in ((["--set", "simulation.nonsense=1"], "nonsense"),
                       (["--scenarios", "no_such_scenario"], "no_such_scenario"),
                       (["--reference-set", "flight_timestep"], "KEY=VALUE")):
        code = main(["equivalence", "--out", str(tmp_path / "x"), *argv])
        err = capsys.readouterr().err.strip().splitlines()
        assert code == 2 and len(err) == 1 and says in err[0], (argv, err)
        assert not (tmp_path / "x").exists()
