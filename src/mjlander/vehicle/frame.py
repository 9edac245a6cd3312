"""The rotors' layout (vehicle.frame) and the control effectiveness it gives.

Each rotor k at (x_k, y_k) m from the centre of mass (body axes: x forward, y left, z up), of
spin s_k (+1: its drag torque on the body is +z, the rotor turning clockwise seen from above)
and motor speed w_k rad/s, gives the thrust K w_k along body +z and the torque K K_psi s_k w_k
about it (the paper's eqs. (8)-(9), linear in the speed). The four demands the controller
makes, u = (u_z N, u_theta N m about body +y, u_phi N m about +x, u_psi N m about +z), are
then u = B w with, column k,

    B[:, k] = K (1, -x_k, y_k, K_psi s_k)

(tau_y = -x F_z, tau_x = y F_z). For the paper's plus quadrotor (rotors 1, 2 at -L, +L on x,
3, 4 at +L, -L on y, spins +1 +1 -1 -1) this is eq. (10), kept literally (mixer_matrix); the
other layouts' B is their own. A frame must give all four demands (rank 4) with the same
share of the collective on every rotor (B's pseudo-inverse has a uniform first column: the
centre of thrust over the centre of mass), which the desaturating mixer relies on.

The layouts (our choices of numbering and spin, as PX4's airframes spin them: neighbours
opposite):

* paper: the plus quadrotor of eq. (10), a rudder under each rotor;
* quad_x, hexa_x, octo_x: N = 4, 6, 8 rotors at arm_length, at angles 180/N + k 360/N deg
  counter-clockwise from the nose (k = 0..N-1), spins +1, -1 alternating from the first;
* hexa_ppnnpn: hexa_x's rotors spun P P N N P N around the ring (P +1): the layout Du, Quan,
  Yang and Cai (2015, "Controllability analysis for multirotor helicopter rotor degradation
  and failure", J. Guidance, Control, and Dynamics 38(5)) showed to stay controllable when
  one rotor fails, where the alternating hexa_x does not (in hover its opposite rotor must
  stop: measured in the tests);
* x8: the four arms of quad_x, each with an upper rotor (spin as quad_x's) and a lower one of
  the opposite spin 0.2 m below (a coaxial pair; the lower rotor's loss in the upper's wake is
  not modelled: our simplification);
* custom: vehicle.frame.rotors, (x, y, spin) each;
* a user's file (vehicle.mjcf; mjlander.vehicle.user_mjcf): its rotor sites, their axes and
  spins.

A rotor whose axis d_k (a unit vector, body axes) is tilted (vehicle.frame.tilt_deg, or a tilted
site in a user's file) gives the force K w_k d_k at its hub r_k and the torque r_k x K w_k d_k +
K K_psi s_k w_k d_k; of that wrench the allocation controls the four components above, column k

    B[:, k] = K (d_z, (r x d)_y + K_psi s d_y, (r x d)_x + K_psi s d_x, (r x d)_z + K_psi s d_z)

(d = +z: the column above). The rotors' lateral forces (K w d_x, K w d_y) are left to the
position loops, as any other disturbance: the tilts of a canted frame cancel in hover.
"""

from __future__ import annotations

import numpy as np

from mjlander.config import ConfigError, Vehicle

# eq. (10): the paper's rotor positions in units of L and the sign of each reaction torque
PAPER_DIRECTIONS = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
PAPER_SPIN = np.array([1.0, 1.0, -1.0, -1.0])
# the rotor hubs' height above the centre of mass, m (the MJCF's rotor sites), and the lower
# rotor of a coaxial pair's below it (x8): our choices
HUB_HEIGHT = 0.08
COAX_SPACING = 0.2
# hexa_ppnnpn's spins around the ring (P: +1, N: -1), the hexacopter that keeps control after
# one rotor fails (mjlander.vehicle.faults)
PPNNPN = (1.0, 1.0, -1.0, -1.0, 1.0, -1.0)


def is_paper(vehicle: Vehicle) -> bool:
    """Whether the vehicle is the paper's plus quadrotor with its rudders (eq. 10)."""
    return vehicle.frame.layout == "paper" and vehicle.mjcf is None


def rotors(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """The rotor hubs (N, 3) m in the body frame and their spins (N,) of vehicle.frame (or of
    vehicle.mjcf's file)."""
    f, L = vehicle.frame, vehicle.arm_length
    if vehicle.mjcf is not None:
        from mjlander.vehicle import user_mjcf

        user = user_mjcf.read(vehicle.mjcf)
        return user.hubs.copy(), user.spins.copy()
    if f.layout == "paper" and f.tilt_deg != 0:
        raise ConfigError(f"vehicle.frame.tilt_deg [deg]: the paper's frame has upright rotors "
                          f"and rudders (another layout tilts), got {f.tilt_deg!r}")
    if f.layout != "custom" and f.rotors:
        raise ConfigError(f"vehicle.frame.rotors: only for layout custom (layout is "
                          f"{f.layout!r})")
    if f.layout == "paper":
        xy, spin = PAPER_DIRECTIONS * L, PAPER_SPIN.copy()
        z = np.full(4, HUB_HEIGHT)
    elif f.layout in ("quad_x", "hexa_x", "octo_x", "hexa_ppnnpn"):
        n = {"quad_x": 4, "hexa_x": 6, "octo_x": 8, "hexa_ppnnpn": 6}[f.layout]
        a = np.radians(180.0 / n + 360.0 / n * np.arange(n))
        xy = L * np.stack([np.cos(a), np.sin(a)], axis=1)
        spin = np.where(np.arange(n) % 2 == 0, 1.0, -1.0) if f.layout != "hexa_ppnnpn" else \
            np.array(PPNNPN)
        z = np.full(n, HUB_HEIGHT)
    elif f.layout == "x8":
        a = np.radians(45.0 + 90.0 * np.arange(4))
        arm = L * np.stack([np.cos(a), np.sin(a)], axis=1)
        upper = np.where(np.arange(4) % 2 == 0, 1.0, -1.0)
        xy = np.repeat(arm, 2, axis=0)
        spin = np.stack([upper, -upper], axis=1).ravel()
        z = np.tile([HUB_HEIGHT, HUB_HEIGHT - COAX_SPACING], 4)
    else:
        if len(f.rotors) < 4:
            raise ConfigError(f"vehicle.frame.rotors: a custom frame needs at least 4 rotors "
                              f"(x m, y m, spin), got {len(f.rotors)}")
        r = np.asarray(f.rotors, float)
        xy, spin = r[:, :2], r[:, 2].copy()
        z = np.full(len(r), HUB_HEIGHT)
        if np.any(np.hypot(xy[:, 0], xy[:, 1]) < vehicle.rotor_radius):
            raise ConfigError("vehicle.frame.rotors: every hub must be at least rotor_radius "
                              f"({vehicle.rotor_radius:g} m) from the centre")
    return np.column_stack([xy, z]), spin


def axes(vehicle: Vehicle) -> np.ndarray:
    """Each rotor's thrust direction, a unit vector in body axes (N, 3): +z, canted about its
    arm by vehicle.frame.tilt_deg toward the tangent t = z x r / |r| times its spin (the
    lateral thrust's yaw torque the drag torque's sign), or a user file's site axes."""
    if vehicle.mjcf is not None:
        from mjlander.vehicle import user_mjcf

        return user_mjcf.read(vehicle.mjcf).axes.copy()
    hubs, spin = rotors(vehicle)
    out = np.zeros((len(spin), 3))
    out[:, 2] = 1.0
    a = np.radians(vehicle.frame.tilt_deg)
    if a != 0.0:
        r = np.hypot(hubs[:, 0], hubs[:, 1])
        t = np.stack([-hubs[:, 1] / r, hubs[:, 0] / r, np.zeros(len(r))], axis=1)
        out = np.cos(a) * out + (np.sin(a) * spin)[:, None] * t
    return out


def has_rudders(vehicle: Vehicle) -> bool:
    """Whether the frame carries the paper's rudders (its layout only)."""
    return is_paper(vehicle)


def mixer_matrix(vehicle: Vehicle) -> np.ndarray:
    """B: motor speeds (rad/s, N) -> (u_z N, u_theta N m, u_phi N m, u_psi N m), (4, N); the
    paper's layout literally as eq. (10)."""
    K, L, Kpsi = vehicle.thrust_constant, vehicle.arm_length, vehicle.torque_constant
    if is_paper(vehicle):
        return np.array([
            [K, K, K, K],
            [K * L, -K * L, 0.0, 0.0],
            [0.0, 0.0, K * L, -K * L],
            [K * Kpsi, K * Kpsi, -K * Kpsi, -K * Kpsi],
        ])
    hubs, spin = rotors(vehicle)
    d = axes(vehicle)
    if np.all(d[:, 2] == 1.0):
        # + 0.0: a rotor on an axis gives +0.0, not -0.0
        return K * np.stack([np.ones(len(spin)), -hubs[:, 0] + 0.0, hubs[:, 1] + 0.0,
                             Kpsi * spin])
    tau = np.cross(hubs, d) + Kpsi * spin[:, None] * d
    return K * np.stack([d[:, 2], tau[:, 1], tau[:, 0], tau[:, 2]])


def inverse_mixer(vehicle: Vehicle) -> np.ndarray:
    """B^-1 (the paper's eq. 22; 4 rotors) or B's pseudo-inverse (N, 4): the motor speeds of
    least sum of squares that give a demand. Refused (ConfigError): a frame that cannot give
    all four demands, or whose rotors do not share the collective equally."""
    B = mixer_matrix(vehicle)
    if np.linalg.matrix_rank(B) < 4:
        raise ConfigError(f"vehicle.frame: the rotors cannot give thrust, pitch, roll and yaw "
                          f"torque independently (the effectiveness matrix has rank "
                          f"{np.linalg.matrix_rank(B)}; spins balanced? hubs around the "
                          "centre?)")
    Bi = np.linalg.inv(B) if B.shape[1] == 4 else np.linalg.pinv(B)
    c = Bi[:, 0]
    # equal to 1e-6: a file's hubs written to six digits share to 1e-8 (the mixer takes the
    # first rotor's share for all: a moment of 1e-6 of the thrust times the arm at most)
    if np.ptp(c) > 1e-6 * abs(c.mean()):
        why = ("the centre of thrust is off the centre of mass, or the cants' lateral "
               "thrusts do not cancel" if np.any(axes(vehicle)[:, 2] != 1.0) else
               "the centre of thrust is off the centre of mass")
        raise ConfigError("vehicle.frame: the rotors do not share the collective thrust "
                          f"equally ({why}): shares {np.round(c / c.sum(), 4).tolist()}")
    return Bi


def hover_speed(vehicle: Vehicle, g: float) -> float:
    """Each rotor's speed in hover, rad/s (the collective shared equally; a tilted rotor
    lifts with its axis' z)."""
    d = axes(vehicle)
    if np.all(d[:, 2] == 1.0):
        return vehicle.mass * g / len(d) / vehicle.thrust_constant
    return vehicle.mass * g / float(d[:, 2].sum()) / vehicle.thrust_constant


def span(vehicle: Vehicle) -> float:
    """The frame's radius to its farthest rotor tip, m."""
    hubs, _ = rotors(vehicle)
    return float(np.max(np.hypot(hubs[:, 0], hubs[:, 1]))) + vehicle.rotor_radius
