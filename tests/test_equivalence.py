"""mjlander.studies.equivalence: two studies' outcomes and distributions compared (the faster physics
setting against the reference)."""

import numpy as np
import pytest

pytest.importorskip("scipy")

from mjlander.studies.equivalence import compare, main, table  # noqa: E402


def _rows(errors, success):
    return [{"seed": i, "success": s, "position_error": e, "relative_vertical_speed": 1.0 + e}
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


def test_the_command_says_its_usage_in_one_line(tmp_path, capsys):
    assert main([str(tmp_path)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
