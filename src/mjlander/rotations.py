"""Quaternion and Euler-angle helpers, batched. Quaternions are w, x, y, z as in MuJoCo.

Euler angles follow the paper (section 2.2, eqs. 11-13): yaw psi about world z, then pitch theta
about y, then roll phi about x (z-y-x), so the body z axis in the world frame is
(cos phi sin theta cos psi + sin phi sin psi, cos phi sin theta sin psi - sin phi cos psi,
cos phi cos theta).
"""

from __future__ import annotations

import numpy as np


def wrap(angle):
    """Angle wrapped to [-pi, pi), rad. Eqs. (33)-(34): the shorter way round."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def quat_to_euler(q):
    """Euler angles (theta, phi, psi) in rad from quaternions, shapes (..., 4) -> (..., 3).

    Returned in the paper's order: pitch theta (about y), roll phi (about x), yaw psi (about z).
    """
    q = np.asarray(q)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(q.shape[:-1] + (3,))
    out[..., 1] = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    out[..., 0] = np.arcsin(clip(2.0 * (w * y - z * x), -1.0, 1.0))
    out[..., 2] = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return out


def euler_to_quat(theta, phi, psi):
    """Quaternions (w, x, y, z) from z-y-x Euler angles in rad, broadcast to (..., 4)."""
    cy, sy = np.cos(0.5 * np.asarray(psi)), np.sin(0.5 * np.asarray(psi))
    cp, sp = np.cos(0.5 * np.asarray(theta)), np.sin(0.5 * np.asarray(theta))
    cr, sr = np.cos(0.5 * np.asarray(phi)), np.sin(0.5 * np.asarray(phi))
    return np.stack([cr * cp * cy + sr * sp * sy,
                     sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy], axis=-1)


def quat_rotate(q, v):
    """Rotate vectors v (..., 3) from body to world by quaternions q (..., 4)."""
    q = np.asarray(q)
    w, u = q[..., :1], q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def tilt(q):
    """Angle between body z and world z, rad, shape (...,)."""
    q = np.asarray(q)
    zz = 1.0 - 2.0 * (q[..., 1] ** 2 + q[..., 2] ** 2)
    return np.arccos(np.clip(zz, -1.0, 1.0))


def nautical_to_yaw(heading_deg):
    """Yaw psi (rad, about +z, world x north, y west) of a nautical heading (deg clockwise from N)."""
    return wrap(-np.radians(heading_deg))


def yaw_to_nautical(psi):
    """Nautical heading in deg [0, 360) of a yaw angle in rad."""
    return np.degrees(-np.asarray(psi)) % 360.0


def clip(x, lo, hi):
    """np.clip(x, lo, hi) for lo <= hi, with less call overhead (same values, bit for bit)."""
    return np.minimum(np.maximum(x, lo), hi)


def rownorm(x):
    """np.linalg.norm(x, axis=1), computed the same way (same values, bit for bit)."""
    return np.sqrt(np.add.reduce(x * x, axis=1))
