"""The package as a user installs it: a wheel, not a checkout.

The wheel is built from a copy of what the sdist would hold (pyproject.toml, README.md, src/,
models/, scenarios/), installed non-editable into a fresh virtual environment, and flown from a
folder outside the checkout, so nothing can be found through the checkout's layout.
"""

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# builds and installs a wheel, flies from it
pytestmark = pytest.mark.slow


def _run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kw)
    assert r.returncode == 0, f"{cmd}\nstdout:\n{r.stdout}\nstderr:\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(wheel path, the venv's bin folder, a working folder outside the checkout)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    for name in ("src", "models", "scenarios"):
        shutil.copytree(ROOT / name, src / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "*.nbi",
                                                      "*.nbc"))
    dist = tmp / "dist"
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
          "--disable-pip-version-check", "-q", "-w", str(dist), str(src)])
    (wheel,) = dist.glob("mjlander-*.whl")
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", str(venv)])
    bin_ = venv / "bin"
    _run([str(bin_ / "python"), "-m", "pip", "install", "--no-deps", "--no-index",
          "--disable-pip-version-check", "-q", str(wheel)])
    # the dependencies (mujoco, numba, ...) come from this interpreter's environment, appended
    # after the venv's own site-packages: a path in a .pth file is not itself scanned for .pth
    # files, so this environment's editable mjlander stays invisible there
    site = _run([str(bin_ / "python"), "-c",
                 "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
    Path(site, "zz_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    work = tmp / "elsewhere"
    work.mkdir()
    return wheel, bin_, work


def test_wheel_carries_models_scenarios_and_gains(installed):
    wheel, _, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in ("models/scene.xml", "models/quadrotor.xml", "models/deck.xml",
              "models/frigate_hydro.npz", "models/ship_motion_ss5_example.csv",
              "models/airwake_synthetic.nc", "scenarios/gains/airwake.yaml",
              "scenarios/hover.yaml", "scenarios/ship_landing.yaml",
              "scenarios/gains/mjlander.yaml", "scenarios/gains/heavy.yaml"):
        assert f"mjlander/{f}" in names, f
    assert sum(n.startswith("mjlander/scenarios/") and n.endswith(".yaml") for n in names) == \
        len(list((ROOT / "scenarios").glob("*.yaml"))) + len(list((ROOT / "scenarios" /
                                                                    "gains").glob("*.yaml")))


def test_wheel_carries_every_package_of_the_checkout(installed):
    """No package can be left out (a hand-kept list once left mjlander.envs out of the wheel)."""
    wheel, _, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    src = ROOT / "src"
    # the checkout's files, through the links to models/ and scenarios/
    files = [Path(d, f).relative_to(src) for d, _, fs in os.walk(src, followlinks=True)
             for f in fs if "__pycache__" not in Path(d).parts]
    packages = sorted(str(f.parent) for f in files if f.name == "__init__.py")
    assert "mjlander/models" in packages and "mjlander/scenarios/gains" in packages, packages
    assert "mjlander/envs" in packages and "mjlander/tasks/landing" in packages, packages
    for pkg in packages:
        assert f"{pkg}/__init__.py" in names, pkg
    # and every module of each: the wheel's Python files are the checkout's
    modules = {str(f) for f in files if f.suffix == ".py"}
    assert modules == {n for n in names if n.endswith(".py")}


def test_wheel_declares_the_training_extra(installed):
    """``pip install 'mjlander[train]'`` from the wheel brings Stable-Baselines3 (and its torch;
    not installed here: the suite stays small) beside Gymnasium."""
    wheel, _, _ = installed
    zf = zipfile.ZipFile(wheel)
    (meta,) = [n for n in zf.namelist() if n.endswith(".dist-info/METADATA")]
    text = zf.read(meta).decode()
    assert "Provides-Extra: train" in text
    reqs = [line for line in text.splitlines() if line.startswith("Requires-Dist:")
            and 'extra == "train"' in line]
    assert any("stable-baselines3" in r for r in reqs) and any("gymnasium" in r for r in reqs)


def test_installed_wheel_makes_and_steps_a_gymnasium_environment(installed):
    """What the README advertises for RL users, from the wheel: ``mjlander[rl]`` declares
    Gymnasium, and ``import mjlander.envs`` registers environments that make, reset and step."""
    _, bin_, work = installed
    env = dict(os.environ, MUJOCO_GL="osmesa", NUMBA_DISABLE_JIT="1")
    script = (
        "import importlib.metadata as md, gymnasium, numpy as np\n"
        "import mjlander.envs\n"
        "rl = [r for r in md.requires('mjlander') if 'extra == \"rl\"' in r]\n"
        "assert any(r.startswith('gymnasium') for r in rl), rl\n"
        "e = gymnasium.make('mjlander/Hover-v0')\n"
        "obs, info = e.reset(seed=1)\n"
        "assert e.observation_space.contains(obs)\n"
        "for _ in range(5):\n"
        "    obs, r, term, trunc, info = e.step(e.action_space.sample())\n"
        "assert np.all(np.isfinite(obs)) and np.isfinite(r)\n"
        "print(mjlander.envs.__file__)\n")
    where = _run([str(bin_ / "python"), "-c", script], cwd=work, env=env).stdout.strip()
    assert Path(where).is_relative_to(bin_.parent), where   # the wheel's copy, not the checkout


def test_installed_wheel_flies_a_shipped_scenario_by_name(installed):
    _, bin_, work = installed
    # the kernels run as plain Python: this checks the packaging, and a fresh install would
    # otherwise compile every kernel anew (~15 s)
    env = dict(os.environ, MUJOCO_GL="osmesa", NUMBA_DISABLE_JIT="1")
    where = _run([str(bin_ / "python"), "-c",
                  "import mjlander.vehicle.model as m; print(m.__file__)"],
                 cwd=work, env=env).stdout.strip()
    assert Path(where).is_relative_to(bin_.parent), where   # the wheel's copy, not the checkout
    listed = _run([str(bin_ / "mjlander"), "scenarios"], cwd=work, env=env).stdout
    assert "hover " in listed and "ship_landing " in listed
    _run([str(bin_ / "mjlander"), "run", "hover", "--out", "x", "--set",
          "simulation.duration=2"], cwd=work, env=env)
    res = json.loads((work / "x" / "results.json").read_text())
    assert res["status"] == "completed" and res["sim_time"] == pytest.approx(2.0)
    # a shipped scenario's includes and the mjlander profile's tuned gains come from the
    # package data too
    import yaml

    gains = yaml.safe_load((ROOT / "scenarios" / "gains" / "heavy.yaml").read_text())
    check = ("from mjlander.config import load_scenario; "
             "sc = load_scenario('ship_landing_heavy'); "
             "print(sc.controller.profile, repr(sc.controller.gains.z.kp))")
    out = _run([str(bin_ / "python"), "-c", check], cwd=work, env=env).stdout.split()
    assert out == ["mjlander", repr(gains["controller"]["gains"]["z"]["kp"])]
    # the weather's scenarios, the shipped CFD-format airwake and a user's ship data, from the
    # wheel: `mjlander ship import` of a Capytaine dataset, flown as ship.response
    check = ("from mjlander.config import load_scenario, override; "
             "from mjlander.world.air.wind import airwake_field; "
             "sc = load_scenario('ship_landing_ss5'); "
             "f = airwake_field('airwake_synthetic.nc'); "
             "print(sc.air.turbulence_model, sc.controller.gains.theta.kp, f.reference_speed)")
    out = _run([str(bin_ / "python"), "-c", check], cwd=work, env=env).stdout.split()
    assert out == ["marine", "25.0", "20.0"]
    _run([str(bin_ / "mjlander"), "ship", "import",
          str(ROOT / "tests" / "data" / "capytaine_wigley40_speed.nc"), "--roll-damping",
          "0.05", "--out", "ship.npz"], cwd=work, env=env)
    check = ("from mjlander.config import load_scenario, override; "
             "from mjlander.sim.deck import _response; "
             "sc = override(load_scenario('ship_landing_ss4'), 'ship.response', 'ship.npz'); "
             "print(_response(None, sc.sea, 'ship.npz').speed.tolist())")
    out = _run([str(bin_ / "python"), "-c", check], cwd=work, env=env).stdout.strip()
    assert out == "[0.0, 4.0]"
    # and a ship from its hull, from the wheel: `mjlander ship build` (the hydro extra declares
    # Capytaine) of a small parametric hull, read back as a hull database
    check = ("import importlib.metadata as md; "
             "print(any(r.startswith('capytaine') and 'extra == \"hydro\"' in r "
             "for r in md.requires('mjlander')))")
    assert _run([str(bin_ / "python"), "-c", check], cwd=work, env=env).stdout.strip() == "True"
    _run([str(bin_ / "mjlander"), "ship", "build", "--length", "40", "--beam", "6", "--draught",
          "2.5", "--block", "0.5", "--gm", "0.8", "--speeds", "0,4", "--max-frequency", "1.5",
          "--frequency-step", "0.25", "--heading-step", "90", "--out", "hull.npz"], cwd=work,
         env=env)
    check = ("from mjlander.world.ship.rao import ShipResponse; "
             "print(ShipResponse('hull.npz').speed.tolist())")
    out = _run([str(bin_ / "python"), "-c", check], cwd=work, env=env).stdout.strip()
    assert out == "[0.0, 4.0]"
