"""The compiled per-step kernels (mjlander.core.jit) compute what their Python source says.

numba compiles the same source that NUMBA_DISABLE_JIT=1 runs as plain Python; the two use the
same libm, so a landing flown both ways must agree to rounding (a wrong translation, say of
Python's float modulo or of a NaN comparison, would show as a different path). The landing near
the ship reaches touchdown, so every kernel of the loop runs: sensing, landing logic with its
descent plan, controller, allocator, deck drive, touchdown monitor, deck lock.
"""

import os
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from mjlander import config
from mjlander.tasks.landing import run_landing

SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from mjlander import config
    from mjlander.tasks.landing import run_landing
    sc = config.load_scenario(sys.argv[1])
    sc = config.override(sc, "ship.start", [30.0, 10.0])
    sc = config.override(sc, "simulation.duration", float(sys.argv[3]))
    res, task = run_landing(sc, [4])
    r = res.recording
    np.savez(sys.argv[2], qpos=r.qpos, u=r.u, force=r.extra["contact_force"],
             phase=r.extra["phase"], status=int(res.status[0]))
""")


def fly(scenario, out, duration, jit: bool):
    env = dict(os.environ)
    if jit:
        env.pop("NUMBA_DISABLE_JIT", None)
    else:
        env["NUMBA_DISABLE_JIT"] = "1"
    subprocess.run([sys.executable, "-c", SCRIPT, str(scenario), str(out), str(duration)],
                   env=env, check=True)
    return np.load(out)


@pytest.mark.slow
def test_compiled_kernels_match_their_python_source(scenario_dir, tmp_path):
    scenario = scenario_dir / "ship_landing.yaml"
    duration = 120.0   # s; it lands, locks and ends at about 47 s
    py = fly(scenario, tmp_path / "py.npz", duration, jit=False)
    nb = fly(scenario, tmp_path / "nb.npz", duration, jit=True)
    # it landed and locked: the touchdown and lock code ran
    assert py["status"] == nb["status"] == 2, (py["status"], nb["status"])
    assert py["phase"].max() == 7 and (py["force"] > 0).any()
    np.testing.assert_array_equal(py["phase"], nb["phase"])
    # bit for bit through the approach and alignment; in the descent the profile's cubic
    # (s**3: numba multiplies, Python calls pow) differs in the last bit, which touchdown's
    # stiff contact amplifies to ~1e-5 m
    descent = int(np.flatnonzero(py["phase"][:, 0] == 3)[0])
    np.testing.assert_array_equal(nb["qpos"][:descent], py["qpos"][:descent])
    np.testing.assert_array_equal(nb["u"][:descent], py["u"][:descent])
    np.testing.assert_allclose(nb["qpos"], py["qpos"], rtol=0, atol=1e-4)
    np.testing.assert_allclose(nb["force"], py["force"], rtol=0, atol=1.0)
    # and the compiled run in this process is the one of the subprocess, bit for bit
    sc = config.override(config.override(config.load_scenario(scenario), "ship.start",
                                          [30.0, 10.0]), "simulation.duration", duration)
    res, _ = run_landing(sc, [4])
    np.testing.assert_array_equal(res.recording.qpos, nb["qpos"])


def test_a_cache_index_left_by_another_version_is_a_miss_not_an_error(tmp_path):
    """numba unpickles a kernel's cached types before it checks the source's stamp: an index
    naming a module that no longer exists (a kernel moved since it was cached) raised on import.
    A kernel reads it as empty, compiles again and writes a good index."""
    import subprocess
    import sys

    (tmp_path / "cached_mod.py").write_text(
        "from mjlander.core.jit import kernel\n\n\n@kernel\ndef plus_one(x):\n    return x + 1\n")
    run = [sys.executable, "-c", "import cached_mod; print(cached_mod.plus_one(41))"]
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_DISABLE_JIT"}
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path)] + sys.path)
    first = subprocess.run(run, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert first.stdout.strip() == "42", first.stderr
    (index,) = (tmp_path / "__pycache__").glob("cached_mod.plus_one-*.nbi")
    with open(index, "rb") as f:
        version = pickle.load(f)       # numba's version header, kept
    with open(index, "wb") as f:       # types pickled by a package whose module has gone
        pickle.dump(version, f, protocol=-1)
        f.write(b"cmjlander_gone_module\nRecord\n.")
    again = subprocess.run(run, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert again.returncode == 0 and again.stdout.strip() == "42", again.stderr
    with open(index, "rb") as f:       # written anew, readable
        pickle.load(f)
        stamp, overloads = pickle.loads(f.read())
    assert overloads


def test_an_entry_point_computes_what_its_kernel_computes():
    """core.jit.entry: after a call, the kernel's one compiled version called directly gives the
    dispatcher's results and writes its outputs in place (the loop's state check here); a
    kernel with several compiled versions is left to numba's dispatch."""
    from mjlander.core.jit import entry, kernel
    from mjlander.sim.checks import check_state

    rng = np.random.default_rng(2)
    qpos, qvel = rng.normal(0, 1, (5, 7)), rng.normal(0, 1, (5, 6))
    qpos[:, 3:7] /= np.linalg.norm(qpos[:, 3:7], axis=1, keepdims=True)
    qvel[2, 0] = np.nan
    ref, warning = np.zeros((5, 3)), np.zeros((5, 8, 2), np.int32)
    warning[4, 1, 1] = 1
    args = (qpos, qvel, 0, ref, 1.0, np.cos(0.5), warning)
    want, got = np.zeros(5, np.int64), np.zeros(5, np.int64)
    found = check_state(*args, want)
    fast = entry(check_state)
    if os.environ.get("NUMBA_DISABLE_JIT") == "1":
        assert fast is check_state
    elif len(check_state.overloads) == 1:
        assert fast is not check_state
    assert fast(*args, got) == found and found != 0
    np.testing.assert_array_equal(got, want)

    @kernel
    def twice(x):
        return 2 * x

    twice(1.5), twice(np.ones(2))
    assert entry(twice) is twice or os.environ.get("NUMBA_DISABLE_JIT") == "1"
