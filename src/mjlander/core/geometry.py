"""Quaternion and Euler-angle helpers, batched. Quaternions are w, x, y, z as in MuJoCo.

Euler angles follow the paper (section 2.2, eqs. 11-13): yaw psi about world z, then pitch theta
about y, then roll phi about x (z-y-x), so the body z axis in the world frame is
(cos phi sin theta cos psi + sin phi sin psi, cos phi sin theta sin psi - sin phi cos psi,
cos phi cos theta).
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.core.jit import clip1, kernel


def wrap(angle):
    """Angle wrapped to [-pi, pi), rad, for arrays (jit.wrap1 is the scalar kernel)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def quat_to_euler(q):
    """Euler angles (theta, phi, psi) in rad from quaternions, shapes (..., 4) -> (..., 3).

    Returned in the paper's order: pitch theta (about y), roll phi (about x), yaw psi (about z).
    """
    q = np.asarray(q, dtype=float)
    flat = np.ascontiguousarray(q.reshape(-1, 4))
    out = np.empty((len(flat), 3))
    _quat_to_euler(flat, out)
    return out.reshape(q.shape[:-1] + (3,))


@kernel
def euler1(w, x, y, z):
    """(theta, phi, psi), rad, of one quaternion w x y z (scalar kernel of quat_to_euler)."""
    phi = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    theta = math.asin(clip1(2.0 * (w * y - z * x), -1.0, 1.0))
    psi = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return theta, phi, psi


@kernel
def _quat_to_euler(q, out):
    for i in range(q.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = euler1(q[i, 0], q[i, 1], q[i, 2], q[i, 3])


def euler_to_quat(theta, phi, psi):
    """Quaternions (w, x, y, z) from z-y-x Euler angles in rad, broadcast to (..., 4)."""
    angles = [np.asarray(a, dtype=float) for a in (theta, phi, psi)]
    shape = np.broadcast_shapes(*(a.shape for a in angles))
    th, ph, ps = (np.ascontiguousarray(np.broadcast_to(a, shape)).ravel() for a in angles)
    out = np.empty(shape + (4,))
    _euler_to_quat(th, ph, ps, out.reshape(-1, 4))
    return out


@kernel
def quat1(theta, phi, psi):
    """Quaternion (w, x, y, z) of z-y-x Euler angles, rad (scalar kernel of euler_to_quat)."""
    cy, sy = math.cos(0.5 * psi), math.sin(0.5 * psi)
    cp, sp = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cr, sr = math.cos(0.5 * phi), math.sin(0.5 * phi)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


@kernel
def _euler_to_quat(theta, phi, psi, out):
    for i in range(theta.shape[0]):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = quat1(theta[i], phi[i], psi[i])


@kernel
def rotate1(w, x, y, z, vx, vy, vz):
    """v + w t + u x t with t = 2 u x v, u = (x, y, z): v rotated by one quaternion."""
    tx, ty, tz = 2.0 * (y * vz - z * vy), 2.0 * (z * vx - x * vz), 2.0 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz),
            vz + w * tz + (x * ty - y * tx))


def tilt(q):
    """Angle between body z and world z, rad, shape (...,)."""
    q = np.asarray(q, dtype=float)
    flat = np.ascontiguousarray(q.reshape(-1, 4))
    out = np.empty(len(flat))
    _tilt(flat, out)
    return out.reshape(q.shape[:-1])


@kernel
def _tilt(q, out):
    for i in range(q.shape[0]):
        out[i] = tilt1(q[i, 1], q[i, 2])


@kernel
def tilt1(x, y):
    """Tilt (rad) of a quaternion with vector part (x, y, .): acos of its body z's world z."""
    return math.acos(clip1(1.0 - 2.0 * (x ** 2 + y ** 2), -1.0, 1.0))


def nautical_to_yaw(heading_deg):
    """Yaw psi (rad, about +z, world x north, y west) of a nautical heading (deg clockwise from N)."""
    return wrap(-np.radians(heading_deg))


def rownorm(x):
    """np.linalg.norm(x, axis=1), computed the same way (same values, bit for bit)."""
    return np.sqrt(np.add.reduce(x * x, axis=1))


@kernel
def rotate_zyx1(yaw, pitch, roll, v):
    """Rz(yaw) Ry(pitch) Rx(roll) v (3,): the deck's rotation of a vector in the ship's axes."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    x0, y0, z0 = v[0], v[1] * cr - v[2] * sr, v[1] * sr + v[2] * cr
    x1, z1 = x0 * cp + z0 * sp, -x0 * sp + z0 * cp
    return x1 * cy - y0 * sy, x1 * sy + y0 * cy, z1


@kernel
def euler_axes1(yaw, pitch):
    """The world directions of the pitch (Rz y) and roll (Rz Ry x) hinges' axes; yaw's is z."""
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    return -sy, cy, cp * cy, cp * sy, -sp


@kernel
def lever_velocity1(yaw, pitch, yaw_rate, pitch_rate, roll_rate, rx, ry, rz):
    """The world angular velocity (yaw, pitch, roll rates about their hinges' axes) and the
    velocity it gives the rotated lever (rx, ry, rz): (wx, wy, wz, vx, vy, vz)."""
    ax, ay, bx, by, bz = euler_axes1(yaw, pitch)
    wx = pitch_rate * ax + roll_rate * bx
    wy = pitch_rate * ay + roll_rate * by
    wz = yaw_rate + roll_rate * bz
    return wx, wy, wz, wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
