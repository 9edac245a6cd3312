"""A failure in flight (the scenario's faults section) and the allocation that re-plans
around it.

From the fault's time t_f (per run: faults.time, or drawn from faults.time_range with the run's
own stream "fault"; with faults.phase counted from the run's first entry into that landing
phase) rotor k turns at f x its commanded speed, f = faults.thrust (kind thrust): its thrust and
drag torque scale with it (the paper's thrust and torque are linear in the speed). Kind dropout
is an ESC that cuts out and re-arms: the rotor gives nothing from t_f to t_f + duration, then
turns as commanded again (the rotor's spin-up is the motor lag, vehicle.motor_time_constant, if
any). Kind rudder (the paper's frame): rudder k holds the deflection it had at t_f while the
allocation goes on commanding the others (its thrust loss stays the shared one the allocation
computes for the commanded deflection: at most 3.8 % of that rotor's thrust, at full deflection
against none; our simplification). Undetected,
the allocation goes on as if all rotors worked (the controller's loops fight the lost thrust
and torque). Detected (faults.detected, detection_delay s after t_f), the allocation re-plans:
the effectiveness through the rotors as they are, B' = B diag(1, .., f, .., 1), its
pseudo-inverse the motor speeds of least sum of squares that give the demand (f = 0: the dead
rotor commanded nothing) but for the collective, centred in B's null space (its slowest rotor
as fast as it goes: _centred), and a desaturating mixer that no longer needs the collective shared
equally (mix_general): roll and pitch kept first (scaled down together only if no collective
fits them), the collective as near the demand as fits, the yaw given up first. With the
rotor's share gone a frame may not give every demand: a quadrotor has lost yaw (or more), the
alternating hexa X must stop the rotor opposite the failed one to hover and so keeps no room
for a moment there (it tumbles), the PPNNPN hexa keeps every rotor turning when rotor 1-4
fails (measured by the tests; Du et al. 2015). The paper's rudders are not re-planned (a fault
on the paper's frame is refused when detected).
"""

from __future__ import annotations

import numpy as np

from mjlander.config import ConfigError, Scenario
from mjlander.core.jit import clip1, kernel, max1, min1
from mjlander.core.rng import generators


def fault_times(sc: Scenario, seeds) -> np.ndarray:
    """Each run's fault time, s (nsim,): faults.time, or one draw from faults.time_range
    from the run's own stream (the same alone and in a batch); inf without a fault."""
    seeds = np.atleast_1d(seeds)
    f = sc.faults
    if f is None:
        return np.full(len(seeds), np.inf)
    if f.time_range is None:
        return np.full(len(seeds), float(f.time))
    lo, hi = f.time_range
    return np.array([generators(int(s), "fault").uniform(lo, hi) for s in seeds])


class RotorFault:
    """The scenario's fault for a batch (apply, every control step after the allocation).

    Args:
      sc: the scenario (its faults section; None: no fault, apply does nothing).
      seeds: per simulation, (nsim,).
      allocator: the batch's (mjlander.vehicle.actuation.Allocator): its B, omega_max.

    Attributes:
      times: each run's fault time, s (nsim,); with faults.phase inf until the task reports the
        phase entered (at_phase).
    """

    def __init__(self, sc: Scenario, seeds, allocator):
        f = sc.faults
        self.delay = fault_times(sc, seeds)    # after the start, or after the phase's entry
        self.times = self.delay.copy() if f.phase is None else np.full(len(self.delay), np.inf)
        self.cfg = f
        n = allocator.rotors
        if f.kind == "rudder":
            if not allocator.rudders:
                raise ConfigError("faults.kind: a stuck rudder needs the paper's frame (this "
                                  "one has no rudders)")
            if f.rotor > allocator.rudders:
                raise ConfigError(f"faults.rotor: the frame has {allocator.rudders} rudders "
                                  f"(counted from 1), got {f.rotor}")
            if f.detected:
                raise ConfigError("faults.detected: a stuck rudder is not re-planned (the "
                                  "other rudders and the rotors fly on as commanded); set "
                                  "faults.detected false")
            self.k = f.rotor - 1
            self.held = np.full(len(self.delay), np.nan)   # rad, each run's stuck deflection
            return
        if f.rotor > n:
            raise ConfigError(f"faults.rotor: the frame has {n} rotors (counted from 1), got "
                              f"{f.rotor}")
        if f.detected and allocator.rudders:
            raise ConfigError("faults.detected: re-planning around a failed rotor is for frames "
                              "without rudders (vehicle.frame.layout other than paper); set "
                              "faults.detected false to fly the fault undetected")
        self.k = f.rotor - 1
        scale = np.ones(n)
        scale[self.k] = f.thrust if f.kind == "thrust" else 0.0   # a dropout: dead meanwhile
        b = allocator.B * scale                             # the rotors as they are
        self.Binv = np.linalg.pinv(b)
        self.Binv[scale == 0] = 0.0                         # a dead rotor's row, not 1e-16s
        # the speeds that give no wrench (B' null space, orthonormal columns (n, r)): the
        # freedom the re-planning spends on keeping every rotor inside its range
        live = scale > 0                                    # a dead rotor's speed is moot
        _, sv, vt = np.linalg.svd(b[:, live])
        rank = int((sv > 1e-9 * sv[0]).sum())
        self.null = np.zeros((n, live.sum() - rank))
        self.null[live] = vt[rank:].T
        # the collective through the rotors left, centred: of the speeds that give 1 N of
        # thrust and no moment (the pseudo-inverse's column plus any null-space speeds), those
        # whose slowest live rotor turns fastest, so that in hover every rotor keeps the most
        # room for a moment either way (the pseudo-inverse's own would stop the rotor opposite
        # a dead one on a PPNNPN hexa)
        self.Binv[:, 0] = _centred(self.Binv[:, 0], self.null, live)
        self.omega_max = allocator.omega_max
        self.k_r = allocator.k_r

    def at_phase(self, entered: np.ndarray) -> None:
        """faults.phase: each run's first entry into the phase, s (nsim,; inf before), from
        the task; the fault time follows it."""
        self.times = self.delay + entered

    def apply(self, t: float, u: np.ndarray, alloc) -> None:
        """The fault on this control step's allocation alloc (Allocation; its rows changed in
        place) for the demands u (nsim, 4): re-planned where detected, the failed rotor's
        speed scaled (or cut, a dropout) where failed, a stuck rudder held."""
        f = self.cfg
        failed = t >= self.times - 1e-9
        if f.kind == "dropout":
            failed &= t < self.times + f.duration - 1e-9
        if not failed.any():
            return
        if f.kind == "rudder":
            new = failed & np.isnan(self.held)
            self.held[new] = alloc.rudder[new, self.k]
            alloc.rudder[failed, self.k] = self.held[failed]
            return
        if f.detected:
            rows = np.flatnonzero(failed & (t >= self.times + f.detection_delay - 1e-9))
            if len(rows):
                demand = np.ascontiguousarray(u[rows], dtype=float)   # a copy (fancy index)
                demand[:, 3] *= self.k_r                # no rudders: all of k_r u_psi
                out = np.empty((len(rows), alloc.motor.shape[1]))
                mix_rows_general(demand, self.Binv, self.omega_max, out)
                alloc.motor[rows] = out
        alloc.motor[failed, self.k] *= f.thrust if f.kind == "thrust" else 0.0


def _centred(c, null, live):
    """c + null lambda (n,) with lambda maximising the smallest entry over the live rotors (a
    concave function: coordinate-wise ternary search, 3 passes of 80 steps, lambda within +-10
    |c|)."""
    lam = np.zeros(null.shape[1])
    span = 10.0 * np.abs(c).max()

    def worst(x):
        return float((c + null @ x)[live].min())

    for _ in range(3):
        for j in range(len(lam)):
            a, b = -span, span
            for _ in range(80):
                x1, x2 = lam.copy(), lam.copy()
                x1[j], x2[j] = a + (b - a) / 3, b - (b - a) / 3
                if worst(x1) < worst(x2):
                    a = x1[j]
                else:
                    b = x2[j]
            lam[j] = 0.5 * (a + b)
    return c + null @ lam


@kernel
def mix_rows_general(u, Bi, wmax, out):
    """mix_general for every row of u (n, 4) into out (n, N)."""
    for i in range(u.shape[0]):
        mix_general(u[i], Bi, wmax, out[i])


@kernel
def mix_general(u, Bi, wmax, out):
    """Motor speeds in [0, wmax] for one demand u (4,) through Bi (N, 4), whose collective
    column need not be uniform: per motor the collective c_k = u_z Bi[k, 0], roll and pitch
    rp_k, yaw y_k; roll and pitch scaled by the largest s in [0, 1] (bisection, 40 steps) for
    which some collective scale t fits every motor, t the nearest such to 1 (a demand beyond
    the rotors left: less thrust, the attitude kept), then as much yaw as the headroom allows
    (the module docstring; mjlander.vehicle.actuation._mix's priorities without its uniform
    collective)."""
    n = out.shape[0]
    c = np.empty(n)
    rp = np.empty(n)
    for k in range(n):
        c[k] = u[0] * Bi[k, 0]
        rp[k] = u[1] * Bi[k, 1] + u[2] * Bi[k, 2]
    lo, hi = _collective_range(c, rp, 1.0, wmax)
    s = 1.0
    if lo > hi:
        a, b = 0.0, 1.0
        for _ in range(40):
            m = 0.5 * (a + b)
            lo, hi = _collective_range(c, rp, m, wmax)
            if lo <= hi:
                a = m
            else:
                b = m
        s = a
        lo, hi = _collective_range(c, rp, s, wmax)
    t = clip1(1.0, lo, hi) if lo <= hi else 0.0
    alpha = np.inf
    for k in range(n):
        base = t * c[k] + s * rp[k]
        y = u[3] * Bi[k, 3]
        if y > 1e-12:
            alpha = min1(alpha, (wmax - base) / y)
        elif y < -1e-12:
            alpha = min1(alpha, -base / y)
    alpha = clip1(alpha, 0.0, 1.0)
    for k in range(n):
        out[k] = clip1(t * c[k] + s * rp[k] + alpha * (u[3] * Bi[k, 3]), 0.0, wmax)


@kernel
def _collective_range(c, rp, s, wmax):
    """The collective scales t for which 0 <= t c_k + s rp_k <= wmax for every motor k: (lo,
    hi), lo > hi where none (a motor with c_k = 0 must fit on its own)."""
    lo, hi = -np.inf, np.inf
    for k in range(c.shape[0]):
        r = s * rp[k]
        if c[k] > 1e-12:
            lo = max1(lo, -r / c[k])
            hi = min1(hi, (wmax - r) / c[k])
        elif c[k] < -1e-12:
            lo = max1(lo, (wmax - r) / c[k])
            hi = min1(hi, -r / c[k])
        elif r < -1e-9 or r > wmax + 1e-9:
            return 1.0, 0.0
    return lo, hi


def describe(sc: Scenario, t_fault: float) -> dict | None:
    """The fault as a touchdown report names it (None without one): t_fault its time in the
    run, s (inf: a phase never entered)."""
    f = sc.faults
    if f is None:
        return None
    out = {"kind": f.kind, "rotor": f.rotor,
           "time": round(float(t_fault), 6) if np.isfinite(t_fault) else None}
    if f.phase is not None:
        out["phase"] = f.phase
    if f.kind == "thrust":
        out["thrust"] = f.thrust
    if f.kind == "dropout":
        out["duration"] = f.duration
    if f.kind != "rudder":
        out.update(detected=f.detected, detection_delay=f.detection_delay)
    return out
