"""Control allocation: body force/torque demands -> motor speeds and rudder deflections.

The mixer is the inverse of the paper's eq. (10) (its eq. 22). Two ways to handle motor limits:

* ``clip``: the paper's, each motor speed clipped to [0, omega_max] on its own. With J_psi = 0.01
  kg m^2 and K_psi = 0.5 m a clipped motor injects a large yaw torque.
* ``desaturate`` (default, as PX4's mixer): roll and pitch are kept first (scaled down together
  only if their spread alone exceeds the motor range), then the collective thrust is shifted to
  fit, and yaw is given up first, added only as far as the remaining headroom allows.

Yaw is shared between the rotors' reaction torque and the rudders so that the total yaw torque is
K_r u_psi (eq. 21): the rudders take (K_r - 1) u_psi up to their deflection limit, the rotors the
rest. Each rudder's side force is lateral_force_ratio * T_i * delta / delta_max and it costs
thrust_loss * (delta / delta_max)^2 of its propeller's thrust; the allocator compensates the loss.
The rudder gains and the thrust loss reach MuJoCo as actuator gain and gear, so they show in
``qfrc_actuator``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mjlander.rotations import clip, rownorm

from mjlander.config import Vehicle
from mjlander.model import ROTOR_DIRECTIONS, SPIN


def mixer_matrix(vehicle: Vehicle) -> np.ndarray:
    """Eq. (10): motor speeds (rad/s) -> (u_z N, u_theta N m, u_phi N m, u_psi N m), shape (4, 4)."""
    K, L, Kpsi = vehicle.thrust_constant, vehicle.arm_length, vehicle.torque_constant
    return np.array([
        [K, K, K, K],
        [K * L, -K * L, 0.0, 0.0],
        [0.0, 0.0, K * L, -K * L],
        [K * Kpsi, K * Kpsi, -K * Kpsi, -K * Kpsi],
    ])


def rowwise_matvec(M: np.ndarray, u: np.ndarray) -> np.ndarray:
    """M @ u[i] for every row i of u, (nsim, k) -> (nsim, m), summed in a fixed order.

    Unlike ``u @ M.T`` (BLAS, whose kernels depend on the batch size), every row's result is
    bit-identical whatever the number of rows, so a simulation gives the same numbers alone or
    in a batch.
    """
    out = u[:, :1] * M[:, 0]
    for j in range(1, M.shape[1]):
        out = out + u[:, j:j + 1] * M[:, j]
    return out


@dataclasses.dataclass
class Allocation:
    """Actuator commands for one control step, all (nsim, ...).

    Attributes:
      motor: motor speeds, rad/s, (nsim, 4).
      rudder: rudder deflections, rad, (nsim, 4).
      thrust_gear: K (1 - loss), N/(rad/s), (nsim,): the thrust actuators' gear z.
      rudder_gain: side force per rad of deflection, N/rad, (nsim, 4).
    """

    motor: np.ndarray
    rudder: np.ndarray
    thrust_gear: np.ndarray
    rudder_gain: np.ndarray


class Allocator:
    """Batched allocation for one vehicle.

    Args:
      vehicle: vehicle parameters.
      mixer: "desaturate" or "clip".
    """

    def __init__(self, vehicle: Vehicle, mixer: str = "desaturate"):
        if mixer not in ("desaturate", "clip"):
            raise ValueError(f"mixer must be 'desaturate' or 'clip', got {mixer!r}")
        self.vehicle = vehicle
        self.mixer = mixer
        self.B = mixer_matrix(vehicle)
        self.Binv = np.linalg.inv(self.B)
        self.omega_max = vehicle.omega_max
        r = vehicle.rudder
        self.k_r = r.k_r
        self.delta_max = math.radians(r.max_deflection_deg)
        self.side = r.lateral_force_ratio
        self.loss = r.thrust_loss
        # radial arm of each rudder's tangential force, m
        self.rudder_arm = vehicle.arm_length * rownorm(ROTOR_DIRECTIONS)
        self._arm = float(self.rudder_arm.mean())
        assert np.allclose(np.abs(SPIN), 1.0)

    def mix(self, u: np.ndarray) -> np.ndarray:
        """Motor speeds (rad/s, (nsim, 4)) for demands u = (u_z, u_theta, u_phi, u_psi), (nsim, 4)."""
        if self.mixer == "clip":
            return clip(rowwise_matvec(self.Binv, u), 0.0, self.omega_max)
        return self._desaturate(u)

    def _desaturate(self, u: np.ndarray) -> np.ndarray:
        wmax = self.omega_max
        Bi = self.Binv
        c = u[:, :1] * Bi[0, 0]                     # the collective (equal for every motor)
        rp = rowwise_matvec(Bi[:, 1:3], u[:, 1:3])   # roll/pitch part
        yaw = u[:, 3:4] * Bi[:, 3]                  # yaw part
        # 1. roll/pitch alone wider than the motor range: scale them down together (a positive
        # scale keeps which motor is highest and lowest, so the extremes scale exactly)
        rp_max, rp_min = rp.max(axis=1, keepdims=True), rp.min(axis=1, keepdims=True)
        scale = np.minimum(1.0, wmax / np.maximum(rp_max - rp_min, 1e-12))
        rp = rp * scale
        # 2. shift the collective so that collective + roll/pitch fits [0, wmax]
        c = clip(c, -(rp_min * scale), wmax - rp_max * scale)
        base = c + rp
        # 3. add as much of the yaw as the headroom allows
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(yaw > 0, (wmax - base) / yaw, np.where(yaw < 0, -base / yaw, np.inf))
        alpha = clip(room.min(axis=1, keepdims=True), 0.0, 1.0)
        return clip(base + alpha * yaw, 0.0, wmax)

    def allocate(self, u: np.ndarray) -> Allocation:
        """Split demands between rotors and rudders.

        Args:
          u: (u_z N, u_theta N m, u_phi N m, u_psi N m), (nsim, 4), already saturated (Table 2).

        Returns:
          The actuator commands.
        """
        K = self.vehicle.thrust_constant
        side, arm = self.side, self._arm
        u_psi = u[:, 3]
        tau = self.k_r * u_psi
        if side * arm > 0:
            # yaw torque at full deflection (N m) is side * arm * uz > 0
            frac = clip((self.k_r - 1.0) * u_psi / (side * arm * np.maximum(u[:, 0], 1e-9)),
                        -1.0, 1.0)
        else:
            frac = np.zeros_like(u_psi)
        keep = 1.0 - self.loss * frac * frac                  # net / gross thrust
        gross = u[:, 0] / keep
        tau_rudder = frac * side * arm * gross
        demand = np.empty_like(u)
        demand[:, 0] = gross
        demand[:, 1] = u[:, 1] / keep
        demand[:, 2] = u[:, 2] / keep
        demand[:, 3] = tau - tau_rudder
        motor = self.mix(demand)
        # the mixer may have moved the collective (desaturation): re-aim the rudders at the
        # planned torque with the thrust the rotors really give
        actual = K * motor.sum(axis=1)
        pos = actual > 0
        refit = np.where(pos, tau_rudder / np.where(pos, side * arm * actual, 1.0), 0.0)
        frac = clip(np.where(np.isnan(refit), 0.0, refit), -1.0, 1.0)
        keep = 1.0 - self.loss * frac * frac
        delta = np.repeat((frac * self.delta_max)[:, None], 4, axis=1)
        gain = (side * K / self.delta_max) * motor if self.delta_max > 0 else 0 * motor
        return Allocation(motor=motor, rudder=delta, thrust_gear=K * keep, rudder_gain=gain)
