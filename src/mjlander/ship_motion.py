"""The ship's heave, roll and pitch in a spectral sea, in the time domain, for a ship moving on
any track (turning included): the motion a deck will be driven by.

Each component k of the sea (mjlander.sea) reaches the ship's centre of motion with the phase
theta_k(t) = omega_k t - k_k . x(t) + phi_k (so its rate is the encounter frequency for the
ship's velocity), at the heading beta_k = h - psi_k relative to the bow (h the ship's nautical
heading, psi_k the component's direction of travel, both clockwise; beta: Capytaine's, 0
following, pi/2 travelling to port). The motion of each degree of freedom is

  q(t) = sum_k a_k Re(conj(H_q(omega_k, beta_k)) e^(i theta_k))

(Capytaine's transfer functions are for a time dependence e^(-i omega t), ours e^(+i theta):
hence the conjugate), its rate and acceleration those of the same sum with i omega_e and
-omega_e^2; the slow change of beta while the ship turns is left out of the rates. Roll is
positive port side up (about the bow-pointing axis), pitch positive bow down, heave up; the spot
at (x_s forward, y_s to port) of the centre of motion rises by heave + y_s roll - x_s pitch to
first order.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Sea
from mjlander.jit import kernel
from mjlander.rao import DOFS, ShipResponse
from mjlander.sea import SeaComponents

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
        self._db = float(b[1] - b[0])
        # each component's transfer functions at its own frequency, for every table heading:
        # (nsim, ncomp, 3 dofs, nheadings); per step only the heading is interpolated
        w = self.sea.omega
        cols = np.stack([np.stack([r(d, w, bj) for bj in b], axis=-1) for d in DOFS], axis=2)
        self._re, self._im = np.ascontiguousarray(cols.real), np.ascontiguousarray(cols.imag)
        s = self.sea
        # the components as one array for the per-step kernel: omega, kx, ky, amplitude, phase,
        # direction of travel, (nsim, ncomp, 6)
        self._comp = np.ascontiguousarray(np.stack([s.omega, s.kx, s.ky, s.amplitude, s.phase,
                                                    s.heading], axis=-1))

    def into(self, t: float, deck: np.ndarray, q: np.ndarray) -> None:
        """The motion at t s into q (nsim, 3, 3) for ships whose track is in deck (DECK_STATE
        rows: pos[:2], vel[:2], yaw = -heading), without Python-side array work (per step)."""
        _motion_rows(float(t), deck, self._comp, self._db, self._re, self._im, q)

    def __call__(self, t: float, xy, heading_deg, velocity) -> np.ndarray:
        """(nsim, 3, 3): [heave, roll, pitch] x [value, rate, acceleration] at t s for ships at
        xy m (nsim, 2), nautical heading_deg (nsim,), velocity m/s (nsim, 2), world frame."""
        n = self.sea.omega.shape[0]
        out = np.empty((n, 3, 3))
        xy = np.ascontiguousarray(np.broadcast_to(np.asarray(xy, float), (n, 2)))
        vel = np.ascontiguousarray(np.broadcast_to(np.asarray(velocity, float), (n, 2)))
        h = np.radians(np.broadcast_to(np.asarray(heading_deg, float), (n,)))
        s = self.sea
        _motion(float(t), xy, np.ascontiguousarray(h), vel, s.omega, s.kx, s.ky, s.amplitude,
                s.phase, s.heading, self._db, self._re, self._im, out)
        return out


@kernel
def _motion(t, xy, heading, vel, omega, kx, ky, amp, phase, travel, db, re, im, out):
    """ShipMotion's sum for every simulation: re, im (nsim, ncomp, 3, nheadings) the
    components' transfer functions on the table's uniform headings (step db rad over [0, pi]);
    beyond pi the mirror (roll changes sign)."""
    nb = re.shape[3]
    for i in range(omega.shape[0]):
        for d in range(3):
            for m in range(3):
                out[i, d, m] = 0.0
        for k in range(omega.shape[1]):
            th = omega[i, k] * t - kx[i, k] * xy[i, 0] - ky[i, k] * xy[i, 1] + phase[i, k]
            we = omega[i, k] - kx[i, k] * vel[i, 0] - ky[i, k] * vel[i, 1]
            beta = (heading[i] - travel[i, k]) % (2 * math.pi)
            roll_sign = 1.0
            if beta > math.pi:
                beta = 2 * math.pi - beta
                roll_sign = -1.0
            j = min(int(beta / db), nb - 2)
            f = beta / db - j
            c, s = math.cos(th), math.sin(th)
            a = amp[i, k]
            for d in range(3):
                hr = (1 - f) * re[i, k, d, j] + f * re[i, k, d, j + 1]
                hi = (1 - f) * im[i, k, d, j] + f * im[i, k, d, j + 1]
                if d == 1:
                    hr, hi = roll_sign * hr, roll_sign * hi
                # Re(conj(H) e^(i th)) = hr cos th + hi sin th
                out[i, d, 0] += a * (hr * c + hi * s)
                out[i, d, 1] += a * we * (-hr * s + hi * c)
                out[i, d, 2] -= a * we * we * (hr * c + hi * s)


@kernel
def _motion_rows(t, deck, comp, db, re, im, out):
    """_motion for ships read from DECK_STATE rows (the track: pos, vel, yaw = -heading)."""
    n = comp.shape[0]
    xy = np.empty((n, 2))
    vel = np.empty((n, 2))
    heading = np.empty(n)
    for i in range(n):
        xy[i, 0], xy[i, 1] = deck[i].pos[0], deck[i].pos[1]
        vel[i, 0], vel[i, 1] = deck[i].vel[0], deck[i].vel[1]
        heading[i] = -deck[i].yaw
    _motion(t, xy, heading, vel, comp[:, :, 0], comp[:, :, 1], comp[:, :, 2], comp[:, :, 3],
            comp[:, :, 4], comp[:, :, 5], db, re, im, out)
