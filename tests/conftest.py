from pathlib import Path

import numpy as np
import pytest

from mjlander.viz.render import choose_backend

choose_backend()  # MUJOCO_GL must be set before the first import of mujoco

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def scenario_dir():
    return SCENARIOS


def actuator_wrench(plant, motor):
    """(F_z N, tau_y, tau_x, tau_z N m) of MuJoCo's qfrc_actuator about the vehicle's origin
    for rotor commands motor, the vehicle at rest and level, and its sideways force (2,): the
    reference the mixers' columns are checked against."""
    import mujoco

    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[plant.thrust_ids] = motor
    mujoco.mj_forward(m, d)
    f = d.qfrc_actuator[plant.qvel_adr:plant.qvel_adr + 6]
    return np.array([f[2], f[4], f[3], f[5]]), f[:2]
