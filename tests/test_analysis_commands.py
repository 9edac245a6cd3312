"""The commands that read finished studies (compare is tested with the equivalence study):
each gives the committed result again from the committed inputs, and bad input one line and
exit code 2."""

import shutil
from pathlib import Path

import pytest

from mjlander.app.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_sea_states_rebuilds_the_committed_table_from_the_committed_studies(tmp_path, capsys):
    src = ROOT / "renders" / "sea_states"
    for runs in src.glob("*/runs.csv"):
        (tmp_path / runs.parent.name).mkdir()
        shutil.copy(runs, tmp_path / runs.parent.name / "runs.csv")
    assert main(["sea-states", str(tmp_path)]) == 0
    assert (tmp_path / "sea_states.md").read_text() == (src / "sea_states.md").read_text()
    assert capsys.readouterr().out == (src / "sea_states.md").read_text()
    # the table exists now: refused without --force, and nothing is rewritten
    before = (tmp_path / "sea_states.md").stat().st_mtime_ns
    assert main(["sea-states", str(tmp_path)]) == 2
    assert "--force" in capsys.readouterr().err
    assert (tmp_path / "sea_states.md").stat().st_mtime_ns == before


def test_sea_states_of_a_folder_without_studies_is_one_line(tmp_path, capsys):
    assert main(["sea-states", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no study found" in err[0]
    assert not (tmp_path / "sea_states.md").exists()


def test_polar_redraws_an_envelope_and_names_a_broken_summary(tmp_path, capsys):
    shutil.copy(ROOT / "renders" / "envelope" / "envelope.json", tmp_path / "envelope.json")
    assert main(["polar", str(tmp_path)]) == 0
    assert (tmp_path / "envelope.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (tmp_path / "envelope.json").write_text('{"cells": []}')
    assert main(["polar", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not an envelope's summary" in err[0]
    assert main(["polar", str(tmp_path / "nothing")]) == 2


@pytest.mark.parametrize("argv, says", [
    (["prediction", "--duration", "5"], "--duration [s]"),
    (["prediction", "--seeds", "0"], "--seeds"),
])
def test_prediction_checks_its_options_before_work(tmp_path, capsys, argv, says):
    assert main(argv + ["--out", str(tmp_path / "p")]) == 2
    assert says in capsys.readouterr().err
    assert not (tmp_path / "p").exists()


def test_seakeeping_writes_what_it_prints_and_keeps_an_existing_file(tmp_path, capsys):
    out = tmp_path / "seakeeping.md"
    assert main(["seakeeping", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert out.read_text() == printed and "| sea state (Hs, Tp) | heading |" in printed
    assert main(["seakeeping", "--out", str(out)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err
