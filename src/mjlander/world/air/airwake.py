"""The air a rotor meets near the ship: the airwake in the lee of the hangar and the deck's
ground effect, per rotor, in the per-step kernels (wind.model: dryden).

Airwake (parametric; its shape and magnitudes are our choices, of the order reported for the
simple frigate shape SFS2 in head winds: a recirculation zone about one hangar height long behind
the hangar face, a shear layer shed from the hangar roof's edge with a downwash in it and
turbulence intensities of 10-20 % there; Forrest and Owen, "An investigation of ship airwakes
using Detached-Eddy Simulation", Computers & Fluids 39, 2010; the 32 m USNA training vessel with a
hangar and flight deck behaves as a backward-facing step, Snyder et al., J. Atmos. Oceanic
Technol. 30, 2013). In the ship's axes (x forward, y to port, z up from the deck), with H the
hangar's height above the deck, xi = (x_hangar - x) / H the distance aft of the hangar face and
zeta = z / H, for wind over deck of speed V from angle theta off the bow (positive from
starboard, "Green" in naval usage; the wind then blows toward port, +y):

  shelter s(theta) = max(cos theta, 0)             head winds shelter the deck; beam and
                                                   stern winds do not
  lateral offset of the wake: y0 = xi H tan(theta) (the wake drifts to leeward)
  deficit   dU / V = deficit  s  e^(-xi / decay)  low(zeta)  across(y)
  downwash  w / V  = -downwash s  (2 xi / (1 + xi^2))  layer(zeta, xi)  across(y)
  intensity dI     = intensity s  e^(-xi / decay)  layer(zeta, xi)  across(y)

with low = 1 below the roof and a Gaussian above it (1/e at 0.5 H); layer a Gaussian (1/e at
0.4 H) about the shear layer, which leaves the roof's edge (zeta = 1 at xi = 0) and descends to
reattach on the deck REATTACH hangar heights aft (zeta_c = max(1 - xi / REATTACH, 0)); across a
Gaussian of the hangar's half width about y0; zero forward of the hangar face. The downwash peaks
one hangar height aft (2 xi / (1 + xi^2) = 1 there). The deficit is taken off the along-wind
component of the air at the rotor, the downwash added to its vertical component, the intensity
added to the Dryden ones (as sigma += dI V).

Ground effect: Cheeseman and Bennett (1955), T / T_inf = 1 / (1 - (R / 4 z)^2) for a rotor of
radius R at a height z above the ground, capped at z = R / 2 (the formula diverges at z = R / 4
and overstates the effect below R / 2: there it gives 1.33), taken from each rotor's hub height
along the deck's normal, over the deck box only (over open sea the surface is far below).
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.core.jit import kernel, layout

GROUND_EFFECT_CAP = 0.5    # z / R below which the Cheeseman-Bennett factor is held
REATTACH = 2.0             # hangar heights aft where the roof's shear layer meets the deck

# the airwake's shape, one record for a batch (AIRWAKE, (1,)): the hangar from the compiled model,
# the magnitudes from the scenario (config.Airwake; our choices, see above)
AIRWAKE = layout(
    ("hangar_x", "f8"),      # m, the hangar's aft face forward of the spot, ship axes
    ("height", "f8"),        # m, the hangar's height above the deck
    ("half_width", "f8"),    # m, the hangar's half width
    ("deficit", "f8"),       # the along-wind deficit's peak, fraction of the wind over deck
    ("downwash", "f8"),      # the downwash's peak, fraction of the wind over deck
    ("intensity", "f8"),     # the added turbulence intensity's peak
    ("decay", "f8"),         # hangar heights, the deficit's and intensity's decay length
)


def airwake_params(hangar, cfg) -> np.ndarray:
    """The AIRWAKE record (1,) of a hangar (its aft face x, height and half width, m: the
    plant's ``hangar``) and the magnitudes of cfg (config.Airwake)."""
    wake = np.zeros(1, AIRWAKE)
    w = wake[0]
    w["hangar_x"], w["height"], w["half_width"] = (float(v) for v in hangar)
    w["deficit"], w["downwash"] = cfg.deficit, cfg.downwash
    w["intensity"], w["decay"] = cfg.intensity, cfg.decay
    return wake


@kernel
def ground_effect(z, radius):
    """Cheeseman-Bennett thrust ratio T / T_inf for a rotor radius m at height z m (capped)."""
    if not (z > 0.0) or radius <= 0.0:
        zr = GROUND_EFFECT_CAP
    else:
        zr = max(z / radius, GROUND_EFFECT_CAP)
    q = 1.0 / (4.0 * zr)
    return 1.0 / (1.0 - q * q)


@kernel
def airwake(x, y, z, speed, theta, wake):
    """The airwake at the ship-axes point (x forward, y to port, z up from the deck) m for wind
    over deck of speed m/s from theta rad off the bow (positive from starboard): (deficit m/s
    along the wind, vertical m/s (up), added turbulence intensity, fraction). wake: the hangar
    and the magnitudes, one AIRWAKE record."""
    hangar_x, height, half_width = wake.hangar_x, wake.height, wake.half_width
    deficit, downwash, intensity, decay = wake.deficit, wake.downwash, wake.intensity, wake.decay
    s = math.cos(theta)
    if s <= 0.0 or speed <= 0.0:
        return 0.0, 0.0, 0.0
    xi = (hangar_x - x) / height
    if xi <= 0.0:
        return 0.0, 0.0, 0.0
    zeta = z / height
    y0 = xi * height * math.tan(theta)
    across = math.exp(-((y - y0) / half_width) ** 2)
    low = 1.0 if zeta <= 1.0 else math.exp(-((zeta - 1.0) / 0.5) ** 2)
    layer = math.exp(-((zeta - max(1.0 - xi / REATTACH, 0.0)) / 0.4) ** 2)
    fall = math.exp(-xi / decay)
    du = deficit * s * fall * low * across * speed
    w = -downwash * s * (2.0 * xi / (1.0 + xi * xi)) * layer * across * speed
    di = intensity * s * fall * layer * across
    return du, w, di
