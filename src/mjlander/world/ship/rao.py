"""The ship's response to waves at its speed: the six motions' transfer functions (RAOs) over wave
frequency, heading and ship speed, solved from the hull's hydrodynamic database
(mjlander.world.ship.hydrodynamics; models/frigate_hydro.npz, from Capytaine: no BEM at run time)
with the roll damping of Ikeda's components (mjlander.world.ship.roll_damping), the ship's
course keeping and, if fitted, its fin stabilisers (mjlander.world.ship.stabilisers).

A regular wave of amplitude a and frequency omega met at heading beta (its direction of travel
relative to the bow: 0 following, pi/2 travelling to port, pi head seas) by a ship at speed U
moves each degree of freedom as a |H| cos(omega_e t + ...), omega_e the encounter frequency
(mjlander.world.ship.wave_motion has the time domain). The table is indexed by the *wave*
frequency: the encounter frequency it was solved at follows from omega, beta and U.

Headings beyond the table's [0, pi] mirror it (port-starboard symmetry): surge, heave and pitch
are the same at beta and 2 pi - beta; sway, roll and yaw change sign. Below the table's lowest
wave frequency the response is held at its edge; above its highest it is zero (waves under 10 m
for the frigate, where every response is below 4 % of its peak). Between table speeds the
transfer functions are cubic (Catmull-Rom) in speed; beyond the table's highest speed the
response is not known and is refused.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mjlander.world.ship.hydrodynamics import (
    DOFS,
    ROLL,
    CourseKeeping,
    HullData,
    solve_motions,
    wave_force,
)
from mjlander.world.ship.roll_damping import Hull, viscous_roll_damping

# dofs whose transfer function changes sign in the port-starboard mirror
ODD = {"sway", "roll", "yaw"}

# the frigate's bilge keels and the amplitude the viscous roll damping is linearised at: our
# choices (a frigate's keels run about 0.3 L; 0.6 m is 3.8 % of the beam, inside Ikeda's range
# of 1-6 %; 5 deg is the helideck's roll limit for landing)
KEEL_LENGTH_FRACTION = 0.3
KEEL_BREADTH = 0.6            # m
ROLL_AMPLITUDE = math.radians(5.0)


def ikeda_hull(info: dict, keel_length_fraction: float = KEEL_LENGTH_FRACTION,
               keel_breadth: float = KEEL_BREADTH) -> Hull:
    """The hull of the database's particulars as roll_damping.Hull: Cb; the midship-section
    coefficient Cm the database holds (midship: mjlander.world.ship.hull_build writes it),
    else the plain Wigley section's 2/3 (y = B/2 (1 - (z/T)^2): the frigate's); the keels at
    the 45-degree point (|dy/dz| = 1) of the section y = B/2 (1 - |z/T|^q), q = Cm/(1 - Cm)
    (hull_build's parametric form, the one of that Cm; Wigley's q = 2: z = -T^2 / B), at the
    keel where the section has no such point."""
    length, beam, t = info["length"], info["beam"], info["draught"]
    zg = info["kg"] - t                                  # G above the waterline, m
    if "midship" in info:
        cm = float(info["midship"])
        s = _bilge_depth(cm / (1 - cm), beam, t)         # the depth over the draught
        z = -s * t
        y = beam / 2 * (1 - s ** (cm / (1 - cm)))
    else:                                                # the plain Wigley section's
        cm = 2.0 / 3.0
        z = -min(t * t / beam, t)
        y = beam / 2 * (1 - (z / t) ** 2)
    return Hull(length=length, beam=beam, draught=t, block=info["volume"] / (length * beam * t),
                midship=cm, og=-zg, keel_length=keel_length_fraction * length,
                keel_breadth=keel_breadth, keel_radius=math.hypot(y, z - zg),
                rho=info.get("rho", 1025.0))


def _bilge_depth(q: float, beam: float, draught: float) -> float:
    """s = -z/T in [0, 1] of the section y = B/2 (1 - s^q)'s 45-degree point: |dy/dz| =
    (B q / 2T) s^(q-1) = 1, s = (2T / (q B))^(1 / (q - 1)); held at the keel (1) where the
    section has no such point, and at the keel for the V-section q = 1 (our choice: its slope
    is the same everywhere)."""
    if abs(q - 1.0) < 1e-9:
        return 1.0
    return min(max((2 * draught / (q * beam)) ** (1 / (q - 1)), 0.0), 1.0)


class ShipResponse:
    """The six transfer functions of one hull over wave frequency, heading and speed.

    Args:
      hull: the database (a HullData or its path; default the frigate's).
      roll_damping: "ikeda" (the components at ROLL_AMPLITUDE and the natural roll frequency,
        per speed) or a number: a flat fraction of the critical roll damping at every speed.
      keeping: the course, track and speed keeping (hydrodynamics.CourseKeeping).
      stabilisers: fin stabilisers (mjlander.world.ship.stabilisers.Fins) or None.
      roll_amplitude: rad, per (speed, heading) ((ns, nh) or a scalar; default
        ROLL_AMPLITUDE): where the viscous roll damping is linearised (in_sea finds it).

    Attributes:
      omega: rad/s (nw,). heading: rad (nh,) over [0, pi]. speed: m/s (ns,).
      transfer: {dof: (ns, nw, nh) complex}, m/m and rad/m, Capytaine's e^(-i omega_e t).
      roll_damping_parts: {component: (ns, nh) N m s/rad}; roll_amplitude: rad (ns, nh), the
      amplitude the viscous roll damping is linearised at; info: the hull's particulars.
    """

    def __init__(self, hull: HullData | str | Path | None = None, roll_damping="ikeda",
                 keeping: CourseKeeping = CourseKeeping(), stabilisers=None,
                 roll_amplitude=None):
        self.hull = hull if isinstance(hull, HullData) else HullData(hull)
        h = self.hull
        self.omega, self.heading, self.speed = h.omega, h.heading, h.speed
        self.info = dict(h.info)
        wn = h.roll_natural_frequency()
        a44 = float(h.radiation(wn)[0][ROLL, ROLL])
        critical = 2 * math.sqrt(h.hydrostatic_stiffness[ROLL, ROLL] *
                                 (h.mass_matrix[ROLL, ROLL] + a44))
        self.info.update(roll_natural_period=2 * math.pi / wn, a44_at_natural=a44,
                         c44=float(h.hydrostatic_stiffness[ROLL, ROLL]),
                         i44=float(h.mass_matrix[ROLL, ROLL]), roll_critical_damping=critical,
                         roll_wave_damping=float(h.radiation(wn)[1][ROLL, ROLL]) / critical)
        ns, nh = len(self.speed), len(self.heading)
        # the roll amplitude each (speed, heading) is linearised at, rad (ns, nh)
        amp = np.full((ns, nh), ROLL_AMPLITUDE) if roll_amplitude is None else \
            np.broadcast_to(np.asarray(roll_amplitude, float), (ns, nh))
        self.roll_amplitude = amp
        if roll_damping == "ikeda":
            ih = ikeda_hull(self.info)
            parts = [[viscous_roll_damping(ih, wn, float(u), float(amp[i, j]))
                      for j in range(nh)] for i, u in enumerate(self.speed)]
            self.roll_damping_parts = {k: np.array([[p[k] for p in row] for row in parts])
                                       for k in parts[0][0]}             # (ns, nh) each
        else:
            self.roll_damping_parts = {"total": np.full((ns, nh), float(roll_damping) *
                                                        critical)}
        viscous = np.zeros((ns, nh, 6, 6))
        viscous[..., ROLL, ROLL] = self.roll_damping_parts["total"]
        self.info["roll_damping"] = self.roll_damping_parts["total"] / critical  # (ns, nh)
        stiff = np.zeros((ns, 6, 6))
        if stabilisers is not None:
            c, b = stabilisers.roll_coefficients(self.speed)
            stiff[:, ROLL, ROLL] = c
            viscous[..., ROLL, ROLL] += np.asarray(b)[:, None]
        self.stabilisers = stabilisers
        # for the heel's oscillator: the fins' stiffness and the damping over headings, (ns,)
        self._roll_extra = (stiff[:, ROLL, ROLL], viscous[..., ROLL, ROLL].mean(axis=1))
        force = wave_force(h)                               # (ns, nw, nh, 6)
        s, w, b = np.meshgrid(self.speed, self.omega, self.heading, indexing="ij")
        xi = solve_motions(h, w, b, s, force, viscous[:, None],
                           keeping=keeping, stiffness=stiff[:, None, None])
        self.transfer = {d: xi[..., k] for k, d in enumerate(DOFS)}

    def natural_roll_period(self) -> float:
        """2 pi sqrt((I44 + A44) / C44), s, from the database's hydrostatics and inertia."""
        return self.info["roll_natural_period"]

    def roll_oscillator(self, speed):
        """The roll at speed m/s ((n,)) as a damped oscillator: natural frequency rad/s, damping
        ratio (wave, viscous and fins) and the share of a steady heeling moment the hull's
        stiffness carries (C44 / (C44 + C_fins)), each (n,); linear between table speeds."""
        u = np.asarray(speed, float)
        i = self.info
        inertia = i["i44"] + i["a44_at_natural"]
        c_fin = np.interp(u, self.speed, self._roll_extra[0])
        b = np.interp(u, self.speed, self._roll_extra[1]) + \
            i["roll_wave_damping"] * i["roll_critical_damping"]
        c = i["c44"] + c_fin
        return np.sqrt(c / inertia), b / (2 * np.sqrt(c * inertia)), i["c44"] / c

    def at_speed(self, dof: str, speed) -> np.ndarray:
        """dof's table at speed m/s: (nw, nh), or (n, nw, nh) for speeds (n,); Catmull-Rom
        between the table's speeds (through each, slopes from the neighbours; the ends' from
        one side)."""
        u = np.atleast_1d(np.asarray(speed, float))
        lo, top = self.speed[0], self.speed[-1]
        if np.any(u > top + 1e-9) or np.any(u < lo - 1e-9):
            raise ValueError(f"ship speed {u.max():g} m/s is outside the response table's "
                             f"{lo:g}-{top:g} m/s")
        t = self.transfer[dof]
        out = np.stack([_catmull_rom(self.speed, t, x) for x in u])
        return out if np.ndim(speed) else out[0]

    def __call__(self, dof: str, omega, beta, speed=0.0) -> np.ndarray:
        """The complex transfer function of dof (m/m or rad/m) at wave frequencies omega rad/s
        and headings beta rad (broadcast together), at one speed m/s."""
        table = self.at_speed(dof, float(speed))
        w, b = np.broadcast_arrays(np.asarray(omega, float), np.asarray(beta, float))
        b = np.mod(b, 2 * math.pi)
        mirror = b > math.pi
        b = np.where(mirror, 2 * math.pi - b, b)
        wi = np.clip(np.searchsorted(self.omega, w) - 1, 0, len(self.omega) - 2)
        bi = np.clip(np.searchsorted(self.heading, b) - 1, 0, len(self.heading) - 2)
        fw = np.clip((w - self.omega[wi]) / (self.omega[wi + 1] - self.omega[wi]), 0.0, 1.0)
        fb = np.clip((b - self.heading[bi]) / (self.heading[bi + 1] - self.heading[bi]), 0.0,
                     1.0)
        h = ((1 - fw) * (1 - fb) * table[wi, bi] + fw * (1 - fb) * table[wi + 1, bi]
             + (1 - fw) * fb * table[wi, bi + 1] + fw * fb * table[wi + 1, bi + 1])
        h = np.where(w > self.omega[-1], 0.0, h)
        return np.where(mirror & (dof in ODD), -h, h)


def _catmull_rom(grid, values, x):
    """values (n, ...) on the uniform-or-not grid (n,) at x: the cubic Hermite through the two
    neighbouring points with Catmull-Rom (finite-difference) slopes."""
    n = len(grid)
    if n == 1:
        return values[0]
    i = int(np.clip(np.searchsorted(grid, x) - 1, 0, n - 2))
    h = grid[i + 1] - grid[i]
    f = (x - grid[i]) / h

    def slope(j):
        lo, hi = max(j - 1, 0), min(j + 1, n - 1)
        return (values[hi] - values[lo]) / (grid[hi] - grid[lo]) * h

    m0, m1 = slope(i), slope(i + 1)
    f2, f3 = f * f, f * f * f
    return ((2 * f3 - 3 * f2 + 1) * values[i] + (f3 - 2 * f2 + f) * m0
            + (-2 * f3 + 3 * f2) * values[i + 1] + (f3 - f2) * m1)


# a random roll of RMS sigma has the equivalent amplitude sqrt(9 pi / 8) sigma for a damping
# quadratic in the rate (Ikeda's harmonic B_eq = B1 + 8/(3 pi) omega phi_a B2 set equal to the
# stochastic linearisation's B1 + sqrt(8 / pi) sigma_rate B2, with sigma_rate = omega sigma)
RANDOM_AMPLITUDE = math.sqrt(9 * math.pi / 8)


def in_sea(sea, stabilisers=None, hull: HullData | None = None, iterations: int = 5,
           ) -> ShipResponse:
    """The frigate's response linearised in sea (a Sea): the viscous roll damping at each
    (speed, heading)'s own roll amplitude (RANDOM_AMPLITUDE x its RMS roll in sea, met with the
    sea's mean direction at that heading) and, with fins (a config.Stabilisers), their gains at
    their saturation's equivalent gain (mjlander.world.ship.stabilisers) against the commanded
    angle's RMS in beam seas; a damped fixed point, from ROLL_AMPLITUDE and unsaturated fins."""
    from mjlander.world.ship.seakeeping import motion_rms
    from mjlander.world.ship.stabilisers import Fins

    hull = hull or HullData()
    fins = Fins(stabilisers) if stabilisers is not None else None
    amp = np.full((len(hull.speed), len(hull.heading)), ROLL_AMPLITUDE)
    gain = np.ones(len(hull.speed))
    beam = int(np.argmin(np.abs(hull.heading - math.pi / 2)))
    for _ in range(iterations):
        if fins is not None:
            fins.gain = gain
        r = ShipResponse(hull, stabilisers=fins, roll_amplitude=amp)
        rms = [[motion_rms(sea, r, float(u), math.degrees(b)) for b in hull.heading]
               for u in hull.speed]
        sigma = np.radians([[x["roll_deg"] for x in row] for row in rms])
        amp = 0.5 * amp + 0.5 * np.maximum(RANDOM_AMPLITUDE * sigma, math.radians(0.5))
        if fins is not None:
            rate = np.radians([row[beam]["roll_rate_deg"] for row in rms])
            r.fin_angle_rms = fins.angle_rms(sigma[:, beam], rate)
            gain = 0.5 * gain + 0.5 * fins.saturation_gain(r.fin_angle_rms)
    return r
