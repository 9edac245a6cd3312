"""The ship's heave, roll and pitch in a spectral sea, in the time domain, for a ship moving on
any track (turning included): the motion a deck will be driven by.

Each component k of the sea (mjlander.world.sea.waves) reaches the ship's centre of motion with the
phase theta_k(t) = omega_k t - k_k . x(t) + phi_k (so its rate is the encounter frequency for the
ship's velocity), at the heading beta_k = h - psi_k relative to the bow (h the ship's nautical
heading, psi_k the component's direction of travel, both clockwise; beta: Capytaine's, 0
following, pi/2 travelling to port). The motion of each degree of freedom is

  q(t) = sum_k a_k Re(conj(H_q(omega_k, beta_k)) e^(i theta_k))

(Capytaine's transfer functions are for a time dependence e^(-i omega t), ours e^(+i theta):
hence the conjugate). Between the table's headings H is interpolated by a cubic (Catmull-Rom:
through every table heading, the slope from its two neighbours; beyond 0 and pi the hull's
port-starboard mirror: heave and pitch even in beta, roll odd), smooth to the first derivative
and local (no ringing from far headings), so that a turning ship's rates are the derivatives of
its motion: with b = d beta / dt (the ship's rate of turn) and omega_e' (its acceleration along
k),

  q'  = sum_k a_k Re((conj(H') b + i omega_e conj(H)) e^(i theta_k))
  q'' = sum_k a_k Re((conj(H'') b^2 + 2 i omega_e b conj(H') + (i omega_e' - omega_e^2)
                      conj(H)) e^(i theta_k))

(the turn rate's own steps, db/dt, left out). Roll is
positive port side up (about the bow-pointing axis), pitch positive bow down, heave up; the spot
at (x_s forward, y_s to port) of the centre of motion rises by heave + y_s roll - x_s pitch to
first order.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Sea
from mjlander.core.jit import kernel
from mjlander.world.sea.waves import SeaComponents
from mjlander.world.ship.rao import DOFS, ShipResponse

# m, the landing spot from the ship's centre of motion in the ship's axes: x forward, y to port,
# z up (the helideck 45 m aft, 5 m above the centre of motion)
SPOT_LEVER = (-45.0, 0.0, 5.0)


class ShipMotion:
    """Heave m, roll rad and pitch rad (with rates and accelerations) of each simulation's ship.

    Args:
      sea: the sea. seeds: per simulation. response: the RAO table (default: the frigate's).
    """

    def __init__(self, sea: Sea, seeds, response: ShipResponse | None = None):
        self.sea = SeaComponents(sea, seeds)
        r = response or ShipResponse()
        self.response = r
        b = r.heading
        if not np.allclose(np.diff(b), b[1] - b[0]) or b[0] != 0.0 or abs(b[-1] - math.pi) > 1e-9:
            raise ValueError("the response table's headings must be uniform over [0, pi]")
        # each component's transfer functions at its own frequency, for every table heading,
        # (nsim, ncomp, 3 dofs, nheadings + 2: heading_table)
        w = self.sea.omega
        cols = np.stack([np.stack([r(d, w, bj) for bj in b], axis=-1) for d in DOFS], axis=2)
        ext = heading_table(cols)
        self._re, self._im = np.ascontiguousarray(ext.real), np.ascontiguousarray(ext.imag)
        self._db = float(b[1] - b[0])
        s = self.sea
        # the components as one array for the per-step kernel: omega, kx, ky, amplitude, phase,
        # direction of travel, (nsim, ncomp, 6)
        self._comp = np.ascontiguousarray(np.stack([s.omega, s.kx, s.ky, s.amplitude, s.phase,
                                                    s.heading], axis=-1))
        self._track = np.zeros((w.shape[0], TRACK))

    def into(self, t: float, deck: np.ndarray, q: np.ndarray) -> None:
        """The motion at t s into q (nsim, 3, 3) for ships whose track is in deck (DECK_STATE
        rows: pos[:2], vel[:2], acc[:2], yaw = -heading, yaw_rate), without Python-side array
        work (per step)."""
        _track_of(deck, self._track)
        _motion(float(t), self._track, self._comp, self._db, self._re, self._im, q)

    def __call__(self, t: float, xy, heading_deg, velocity, turn_rate_deg=0.0,
                 acceleration=(0.0, 0.0)) -> np.ndarray:
        """(nsim, 3, 3): [heave, roll, pitch] x [value, rate, acceleration] at t s for ships at
        xy m (nsim, 2), nautical heading_deg (nsim,), velocity m/s (nsim, 2), world frame,
        turning at turn_rate_deg deg/s (clockwise) with acceleration m/s^2 (nsim, 2)."""
        n = self.sea.omega.shape[0]
        out = np.empty((n, 3, 3))
        tr = np.empty((n, TRACK))
        tr[:, 0:2] = np.broadcast_to(np.asarray(xy, float), (n, 2))
        tr[:, 2] = np.radians(np.broadcast_to(np.asarray(heading_deg, float), (n,)))
        tr[:, 3:5] = np.broadcast_to(np.asarray(velocity, float), (n, 2))
        tr[:, 5] = np.radians(np.broadcast_to(np.asarray(turn_rate_deg, float), (n,)))
        tr[:, 6:8] = np.broadcast_to(np.asarray(acceleration, float), (n, 2))
        _motion(float(t), tr, self._comp, self._db, self._re, self._im, out)
        return out


def heading_table(h: np.ndarray) -> np.ndarray:
    """h (..., 3 dofs, nb) at the table's headings over [0, pi] with one mirrored heading
    before 0 and after pi: (..., 3, nb + 2), heave and pitch even in beta, roll odd."""
    sign = np.array([-1.0 if d == "roll" else 1.0 for d in DOFS])[:, None]
    return np.concatenate([sign * h[..., 1:2], h, sign * h[..., -2:-1]], axis=-1)


# a ship's track for _motion, one row per simulation: x, y m, nautical heading rad, vx, vy m/s,
# rate of turn rad/s (clockwise), ax, ay m/s^2
TRACK = 8


@kernel
def _track_of(deck, track):
    """The track rows of ships read from DECK_STATE rows (pos, vel, acc, yaw = -heading)."""
    for i in range(deck.shape[0]):
        d = deck[i]
        track[i, 0], track[i, 1] = d.pos[0], d.pos[1]
        track[i, 2] = -d.yaw
        track[i, 3], track[i, 4] = d.vel[0], d.vel[1]
        track[i, 5] = -d.yaw_rate
        track[i, 6], track[i, 7] = d.acc[0], d.acc[1]


@kernel
def _catmull_rom(p0, p1, p2, p3, f):
    """The cubic through p1 (f = 0) and p2 (f = 1) with Catmull-Rom slopes: value, d/df, d2/df2."""
    m1, m2 = 0.5 * (p2 - p0), 0.5 * (p3 - p1)
    f2, f3 = f * f, f * f * f
    v = (2 * f3 - 3 * f2 + 1) * p1 + (f3 - 2 * f2 + f) * m1 + (-2 * f3 + 3 * f2) * p2 + \
        (f3 - f2) * m2
    d = (6 * f2 - 6 * f) * p1 + (3 * f2 - 4 * f + 1) * m1 + (-6 * f2 + 6 * f) * p2 + \
        (3 * f2 - 2 * f) * m2
    dd = (12 * f - 6) * p1 + (6 * f - 4) * m1 + (-12 * f + 6) * p2 + (6 * f - 2) * m2
    return v, d, dd


@kernel
def _motion(t, track, comp, db, cre, cim, out):
    """ShipMotion's sum for every simulation (track: TRACK rows; comp: the components, (nsim,
    ncomp, 6); cre, cim: their transfer functions at the table's uniform headings, step db rad
    over [0, pi], with heading_table's mirrored ends, (nsim, ncomp, 3, nb + 2))."""
    nseg = cre.shape[3] - 3          # segments between the table's headings
    for i in range(comp.shape[0]):
        for d in range(3):
            for m in range(3):
                out[i, d, m] = 0.0
        x, y, heading, vx, vy = track[i, 0], track[i, 1], track[i, 2], track[i, 3], track[i, 4]
        b, ax, ay = track[i, 5], track[i, 6], track[i, 7]
        for k in range(comp.shape[1]):
            w, kx, ky, a = comp[i, k, 0], comp[i, k, 1], comp[i, k, 2], comp[i, k, 3]
            th = w * t - kx * x - ky * y + comp[i, k, 4]
            we = w - kx * vx - ky * vy
            dwe = -kx * ax - ky * ay
            # the heading folded into [0, pi]: beyond pi the mirror (roll changes sign, and the
            # folded heading runs backward)
            beta = (heading - comp[i, k, 5]) % (2 * math.pi)
            fold, roll_sign = 1.0, 1.0
            if beta > math.pi:
                beta, fold, roll_sign = 2 * math.pi - beta, -1.0, -1.0
            j = min(int(beta / db), nseg - 1)
            f = beta / db - j
            c, s = math.cos(th), math.sin(th)
            for d in range(3):
                hr, h1r, h2r = _catmull_rom(cre[i, k, d, j], cre[i, k, d, j + 1],
                                            cre[i, k, d, j + 2], cre[i, k, d, j + 3], f)
                hi, h1i, h2i = _catmull_rom(cim[i, k, d, j], cim[i, k, d, j + 1],
                                            cim[i, k, d, j + 2], cim[i, k, d, j + 3], f)
                sg = roll_sign if d == 1 else 1.0
                g1 = sg * fold / db           # d/df -> d/dbeta, and the mirror's signs
                g2 = sg / (db * db)
                hr, hi = sg * hr, sg * hi
                h1r, h1i, h2r, h2i = g1 * h1r, g1 * h1i, g2 * h2r, g2 * h2i
                # Re(conj(X) e^(i th)) = xr cos th + xi sin th; Re(i conj(X) e^(i th)) =
                # xi cos th - xr sin th
                re0, im0 = hr * c + hi * s, hi * c - hr * s
                re1, im1 = h1r * c + h1i * s, h1i * c - h1r * s
                re2 = h2r * c + h2i * s
                out[i, d, 0] += a * re0
                out[i, d, 1] += a * (b * re1 + we * im0)
                out[i, d, 2] += a * (b * b * re2 + 2.0 * we * b * im1 + dwe * im0
                                     - we * we * re0)
