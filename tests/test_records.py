"""runs.csv as a study runs (mjlander.studies.records): each chunk's rows appended, not the file
rewritten (its cost grows with the study, not with its square); a row torn by a kill dropped on
reading; the finished file the same bytes as a study's written at once."""

import os

from mjlander.studies import records, runner


def _rec(i, success=True, **extra):
    return {"index": i, "seed": 100 + i, "status": "landed" if success else "crashed",
            "reason": "r, with a comma", "success": success, "position_error": 0.1 + i / 1e3,
            **extra}


class ChunkedExecutor:
    """Yields the given chunks of records in turn, noting runs.csv's inode and size before each
    (what the study had written when the next chunk arrived)."""

    workers = 1

    def __init__(self, path, chunks):
        self.path, self.chunks, self.seen = path, chunks, []

    def map(self, fn, payloads):
        for chunk in self.chunks:
            st = os.stat(self.path) if self.path.exists() else None
            self.seen.append(None if st is None else (st.st_ino, st.st_size))
            yield chunk


def test_each_chunk_is_appended_to_the_file_not_rewritten(tmp_path):
    path = tmp_path / "runs.csv"
    chunks = [[_rec(4), _rec(5)], [_rec(0, False), _rec(1)], [_rec(2), _rec(3)]]
    ex = ChunkedExecutor(path, chunks)
    recs, interrupted = runner.collect(ex, [None] * 3, [], 6, tmp_path, "test", progress=False)
    assert not interrupted and [r["index"] for r in recs] == list(range(6))
    first, second, third = ex.seen[1], ex.seen[2], (os.stat(path).st_ino, os.stat(path).st_size)
    # the same file grown: one inode, each chunk's rows added at its end
    assert first[0] == second[0] == third[0] and first[1] < second[1] < third[1]
    text = path.read_text()
    assert text.count("\n") == 7 and text.splitlines()[1].startswith("4,104,")
    assert records.read_csv(path) == [_rec(4), _rec(5), _rec(0, False), _rec(1), _rec(2),
                                      _rec(3)]
    # the study's final write in run order gives the bytes of a file written at once
    records.write_csv(path, recs)
    once = tmp_path / "once.csv"
    records.write_csv(once, [_rec(i, i != 0) for i in range(6)])
    assert path.read_bytes() == once.read_bytes()


def test_a_new_column_widens_the_file_once_and_keeps_every_row(tmp_path):
    path = tmp_path / "runs.csv"
    log = records.RunsLog(path, [])
    log.append([_rec(0, False)])
    log.append([_rec(1, mean_error=0.02)])     # a column the first chunk lacked
    ino = os.stat(path).st_ino
    log.append([_rec(2, mean_error=0.03)])
    assert os.stat(path).st_ino == ino          # appended again
    rows = records.read_csv(path)
    assert [r["mean_error"] for r in rows] == [None, 0.02, 0.03]


def test_a_row_torn_by_a_kill_is_dropped_and_a_resume_writes_the_rest_whole(tmp_path):
    path = tmp_path / "runs.csv"
    records.write_csv(path, [_rec(0), _rec(1)])
    with open(path, "a") as f:                  # killed half-way through the next row
        f.write("2,102,landed,x")
    assert [r["index"] for r in records.read_csv(path)] == [0, 1]
    log = records.RunsLog(path, records.read_csv(path))   # a resumed study
    assert path.read_text().endswith("\n")
    log.append([_rec(2)])
    assert [r["index"] for r in records.read_csv(path)] == [0, 1, 2]


def test_a_sweeps_resume_manifest_stays_small_and_exact_for_a_long_axis():
    import json

    import numpy as np

    from mjlander import config
    from mjlander.studies.sweep import sweep_request

    sc = config.load_scenario("ship_landing")
    axis = np.linspace(1.0, 90.0, 100_000)
    req = sweep_request(sc, [("sensors.translation_cutoff", axis)], 1, 0)
    grid = json.dumps(req["grid"])
    assert len(grid) < 300, len(grid)              # was every value: 1.7 MB
    assert req["grid"]["sensors.translation_cutoff"]["count"] == 100_000
    # one value moved by one ulp is another study
    moved = axis.copy()
    moved[50_000] = np.nextafter(moved[50_000], 100.0)
    other = sweep_request(sc, [("sensors.translation_cutoff", moved)], 1, 0)
    assert other["grid"] != req["grid"]
    assert sweep_request(sc, [("sensors.translation_cutoff", axis.copy())], 1, 0) == req
