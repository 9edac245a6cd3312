"""The air near the ship (mjlander.world.air.airwake): the airwake's values where they are
configured and nowhere else, and the Cheeseman-Bennett ground effect."""

import math

import numpy as np
import pytest

from mjlander.world.air.airwake import AIRWAKE, GROUND_EFFECT_CAP, airwake, ground_effect

HANGAR = dict(hangar_x=10.0, height=6.0, half_width=7.0, deficit=0.4, downwash=0.15,
              intensity=0.15, decay=2.0)
WAKE = np.zeros(1, AIRWAKE)
for _k, _v in HANGAR.items():
    WAKE[_k] = _v


def _wake(x, y, z, speed, theta_deg):
    return airwake(x, y, z, speed, math.radians(theta_deg), WAKE[0])


def test_ground_effect_is_cheeseman_bennett_and_capped():
    R = 0.6
    for z in (0.5, 1.0, 2.0):
        assert ground_effect(z, R) == pytest.approx(1.0 / (1.0 - (R / (4 * z)) ** 2))
    assert ground_effect(2.0, R) < 1.006                  # 3.3 radii up: 0.6 % more
    held = 1.0 / (1.0 - (1.0 / (4 * GROUND_EFFECT_CAP)) ** 2)
    assert ground_effect(0.1, R) == pytest.approx(held) == ground_effect(-1.0, R)


def test_the_airwake_is_zero_without_wind_ahead_of_the_hangar_and_in_stern_winds():
    assert _wake(0.0, 0.0, 4.0, 0.0, 0.0) == (0.0, 0.0, 0.0)
    assert _wake(12.0, 0.0, 4.0, 20.0, 0.0) == (0.0, 0.0, 0.0)     # forward of the face
    assert _wake(0.0, 0.0, 4.0, 20.0, 180.0) == (0.0, 0.0, 0.0)    # the hangar is downwind
    assert _wake(0.0, 0.0, 4.0, 20.0, 90.0)[0] == pytest.approx(0.0, abs=1e-12)


def test_the_airwake_has_its_configured_values_in_the_lee_of_the_hangar():
    V = 20.0
    # one hangar height aft, on the shear layer (half-way down from the roof: it reattaches two
    # heights aft), on the centreline, head wind: the deficit e^(-1/2) of its peak, the downwash
    # at its peak (xi = 1), the intensity e^(-1/2) of its peak
    du, w, di = _wake(10.0 - 6.0, 0.0, 3.0, V, 0.0)
    assert du == pytest.approx(0.4 * math.exp(-0.5) * V)
    assert w == pytest.approx(-0.15 * V)
    assert di == pytest.approx(0.15 * math.exp(-0.5))
    # it scales with the wind over deck and falls off with the heading as cos(theta); in a
    # Green 30 wind the wake drifts to port by xi H tan(30 deg)
    assert _wake(4.0, 0.0, 3.0, 2 * V, 0.0)[0] == pytest.approx(2 * du)
    y0 = 1.0 * 6.0 * math.tan(math.radians(30.0))
    assert _wake(4.0, y0, 3.0, V, 30.0)[0] == pytest.approx(du * math.cos(math.radians(30.0)))
    assert abs(_wake(4.0, -y0, 3.0, V, 30.0)[0]) < abs(_wake(4.0, y0, 3.0, V, 30.0)[0])
    # at the roof's height one hangar height aft the layer has gone down: less downwash
    assert abs(_wake(4.0, 0.0, 6.0, V, 0.0)[1]) < 0.5 * abs(w)
    # well above the roof and far aft the wake has gone
    assert abs(_wake(4.0, 0.0, 20.0, V, 0.0)[1]) < 1e-6 * V
    assert _wake(10.0 - 60.0, 0.0, 3.0, V, 0.0)[0] < 0.02 * du     # ten heights aft: e^-5
