from pathlib import Path

import pytest

from mjlander.viz.render import choose_backend

choose_backend()  # MUJOCO_GL must be set before the first import of mujoco

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def scenario_dir():
    return SCENARIOS
