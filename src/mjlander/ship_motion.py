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
        self._w, self._b = r.omega, r.heading
        self._re = np.stack([r.transfer[d].real for d in DOFS])   # (3, nw, nh)
        self._im = np.stack([r.transfer[d].imag for d in DOFS])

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
                s.phase, s.heading, self._w, self._b, self._re, self._im, out)
        return out


@kernel
def _interp(re, im, w_grid, b_grid, w, b, dof):
    """Bilinear interpolation of table dof at (w rad/s, b rad in [0, 2 pi)); the mirror for
    b > pi (roll changes sign); zero above the table."""
    nw, nb = w_grid.shape[0], b_grid.shape[0]
    if w > w_grid[nw - 1]:
        return 0.0, 0.0
    sign = 1.0
    if b > math.pi:
        b = 2 * math.pi - b
        if dof == 1:
            sign = -1.0
    i = min(max(np.searchsorted(w_grid, w) - 1, 0), nw - 2)
    j = min(max(np.searchsorted(b_grid, b) - 1, 0), nb - 2)
    fw = min(max((w - w_grid[i]) / (w_grid[i + 1] - w_grid[i]), 0.0), 1.0)
    fb = min(max((b - b_grid[j]) / (b_grid[j + 1] - b_grid[j]), 0.0), 1.0)
    c00, c10 = (1 - fw) * (1 - fb), fw * (1 - fb)
    c01, c11 = (1 - fw) * fb, fw * fb
    r = (c00 * re[dof, i, j] + c10 * re[dof, i + 1, j] + c01 * re[dof, i, j + 1]
         + c11 * re[dof, i + 1, j + 1])
    m = (c00 * im[dof, i, j] + c10 * im[dof, i + 1, j] + c01 * im[dof, i, j + 1]
         + c11 * im[dof, i + 1, j + 1])
    return sign * r, sign * m


@kernel
def _motion(t, xy, heading, vel, omega, kx, ky, amp, phase, travel, w_grid, b_grid, re, im,
            out):
    for i in range(omega.shape[0]):
        for d in range(3):
            for m in range(3):
                out[i, d, m] = 0.0
        for k in range(omega.shape[1]):
            th = omega[i, k] * t - kx[i, k] * xy[i, 0] - ky[i, k] * xy[i, 1] + phase[i, k]
            we = omega[i, k] - kx[i, k] * vel[i, 0] - ky[i, k] * vel[i, 1]
            beta = (heading[i] - travel[i, k]) % (2 * math.pi)
            c, s = math.cos(th), math.sin(th)
            for d in range(3):
                hr, hi = _interp(re, im, w_grid, b_grid, omega[i, k], beta, d)
                # Re(conj(H) e^(i th)) = hr cos th + hi sin th
                a = amp[i, k]
                out[i, d, 0] += a * (hr * c + hi * s)
                out[i, d, 1] += a * we * (-hr * s + hi * c)
                out[i, d, 2] -= a * we * we * (hr * c + hi * s)
