"""Gain tuning: inner loops on MuJoCo's linearisation, outer loops by batched search.

Inner loops (z, theta, phi, psi). The plant each PID sees is taken from MuJoCo itself:
``mjd_transitionFD`` linearises the vehicle about hover, and each controller output is pushed
through the real allocator (mixer, rudders, thrust loss) to get its column of B. The loop
transfer function is then that discrete-time plant, times the position/angle sensor filter
omega_c / (s + omega_c) and the half-period delay of the zero-order hold at the control rate.
A PID is placed to cross over at the target bandwidth with the target phase margin (the integral
zero a decade below); the margins and the crossover actually reached are measured on the same
frequency response.

Outer loops (x, y: the same gains): random search over batched simulations of the scenario
family (hover in wind and a Lissajous in wind, several seeds per candidate, noise on), every
candidate a simulation of one mujoco.batch batch; the search shrinks around the best candidate.
Deterministic for a given seed.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from mjlander.config import PID, Gains, Scenario, override
from mjlander.studies.metrics import tracking_metrics
from mjlander.tasks.path import run_flight
from mjlander.vehicle import model as model_mod
from mjlander.vehicle.actuation import Allocator
from mjlander.vehicle.controller import LOOPS

INNER = ("z", "theta", "phi", "psi")
# state index (tangent dq) of each loop's measured coordinate, and its controller output column
_COORD = {"z": 2, "theta": 4, "phi": 3, "psi": 5}
_OUTPUT = {"z": 0, "theta": 1, "phi": 2, "psi": 3}


@dataclasses.dataclass
class LoopDesign:
    loop: str
    gains: PID
    bandwidth: float        # rad/s, gain crossover reached
    phase_margin: float     # deg
    gain_margin: float      # dB (inf if none)


def linearize(sc: Scenario):
    """Discrete (A, B) of the vehicle about hover at the physics step, and the plant."""
    plant = model_mod.load(sc.vehicle, with_deck=False, timestep=sc.simulation.timestep)
    m = plant.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("hover").id)
    mujoco.mj_forward(m, d)
    nx = 2 * m.nv + m.na
    A = np.zeros((nx, nx))
    B = np.zeros((nx, m.nu))
    mujoco.mjd_transitionFD(m, d, 1e-6, True, A, B, None, None)
    return A, B, plant, d


def output_columns(sc: Scenario, B: np.ndarray, g: float) -> np.ndarray:
    """B for each controller output (u_z, u_theta, u_phi, u_psi) through the real allocator, about
    hover at gravity g m/s^2."""
    vehicle = model_mod.resolve(sc.vehicle)   # as flown (a user file's mass)
    alloc = Allocator(vehicle, sc.controller.mixer)
    w = vehicle.mass * g
    u0 = np.array([[w, 0.0, 0.0, 0.0]])
    a0 = alloc.allocate(u0)
    cols = []
    for j, h in enumerate((1.0, 0.01, 0.01, 0.001)):
        u = u0.copy()
        u[0, j] += h
        a = alloc.allocate(u)
        dctrl = np.concatenate([a.motor[0] - a0.motor[0], a.rudder[0] - a0.rudder[0]])
        # rudder torque depends on its gain (set from the thrust): scale to the torque it makes
        cols.append(B @ dctrl / h)
    return np.array(cols).T


def response(A, b, row, w, h, cutoff, period):
    """Frequency response of coordinate `row` to one output, with filter and ZOH delay."""
    n = A.shape[0]
    out = np.empty(len(w), complex)
    eye = np.eye(n)
    for i, wi in enumerate(w):
        z = np.exp(1j * wi * h)
        x = np.linalg.solve(z * eye - A, b)
        out[i] = x[row]
    s = 1j * w
    return out * cutoff / (s + cutoff) * np.exp(-s * period / 2)


def _pid_response(pid: PID, w: np.ndarray, wf: float) -> np.ndarray:
    """C(jw) = Kp + Ki / jw + Kd jw F(jw), F the derivative filter wf / (s + wf) (1 if wf = 0)."""
    s = 1j * w
    f = wf / (s + wf) if wf > 0 else 1.0
    return pid.kp + pid.ki / s + pid.kd * s * f


def design_loop(G: np.ndarray, w: np.ndarray, wc: float, pm_deg: float, integral: bool,
                wf: float = 0.0) -> PID:
    """PID crossing over at wc with phase margin pm on the sampled response G(jw).

    The integral zero sits a decade below wc (Ki = Kp wc / 10); wf is the derivative filter.
    """
    g = np.interp(wc, w, G.real) + 1j * np.interp(wc, w, G.imag)
    want = math.radians(-180.0 + pm_deg) - np.angle(g)       # phase the PID must add
    want = (want + math.pi) % (2 * math.pi) - math.pi
    want = float(np.clip(want, math.radians(-10), math.radians(85)))
    target = np.exp(1j * want) / abs(g)                       # the C(j wc) wanted
    p_col = 1.0 - (0.1j if integral else 0.0)                 # d C / d Kp
    f = wf / (1j * wc + wf) if wf > 0 else 1.0
    d_col = 1j * wc * f                                       # d C / d Kd
    M = np.array([[p_col.real, d_col.real], [p_col.imag, d_col.imag]])
    kp, kd = np.linalg.solve(M, [target.real, target.imag])
    kp = max(float(kp), 0.0)   # an infeasible target gives a design that fails its margins
    return PID(kp=kp, ki=kp * wc / 10.0 if integral else 0.0, kd=float(max(kd, 0.0)))


def margins(G: np.ndarray, w: np.ndarray, pid: PID, wf: float = 0.0):
    L = G * _pid_response(pid, w, wf)
    mag = np.abs(L)
    cross = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))
    if len(cross) == 0:
        return float("nan"), float("nan"), float("inf")
    i = cross[-1]
    wc = float(w[i])
    pm = float(180.0 + np.degrees(np.angle(L[i])))
    pm = (pm + 180) % 360 - 180
    ph = np.unwrap(np.angle(L))
    k = np.flatnonzero((ph[:-1] > -np.pi) & (ph[1:] <= -np.pi))
    gm = float(-20 * np.log10(mag[k[0]])) if len(k) else float("inf")
    return wc, pm, gm


def loop_responses(sc: Scenario):
    """Frequencies (rad/s) and each inner loop's plant response G(jw) on the linearisation."""
    A, B, plant, _ = linearize(sc)
    cols = output_columns(sc, B, model_mod.gravity(plant.model))
    w = np.logspace(-2, 2.3, 600)
    out = {}
    for loop in INNER:
        cutoff = sc.sensors.translation_cutoff if loop == "z" else sc.sensors.rotation_cutoff
        out[loop] = response(A, cols[:, _OUTPUT[loop]], _COORD[loop], w, sc.simulation.timestep,
                             cutoff, sc.simulation.control_period)
    return w, out


DEFAULT_BANDWIDTH = {"z": 3.0, "theta": 8.0, "phi": 8.0, "psi": 6.0}


def tune_inner(sc: Scenario, bandwidth: dict | None = None, pm_deg: float = 55.0,
               min_gain_margin: float = 10.0):
    """Design the four inner loops on MuJoCo's linearisation; return their designs.

    bandwidth: crossover targets, rad/s, by loop. A loop without one gets the highest crossover,
    at most DEFAULT_BANDWIDTH, at which the design still reaches the phase margin and a gain
    margin of min_gain_margin dB (motor lag and filters lower it).
    """
    fixed = dict(bandwidth or {})
    w, responses = loop_responses(sc)
    out = []
    for loop in INNER:
        G = responses[loop]
        integral = loop in ("z", "psi")
        if loop in fixed:
            targets = [fixed[loop]]
        else:
            targets = DEFAULT_BANDWIDTH[loop] * 0.85 ** np.arange(25)
        wf = sc.controller.derivative_filter
        for wc_target in targets:
            pid = design_loop(G, w, wc_target, pm_deg, integral, wf)
            wc, pm, gm = margins(G, w, pid, wf)
            # a design whose PD zero sits far below crossover is nearly all derivative: no
            # stiffness against a steady disturbance; keep the zero within wc / 5
            stiff = pid.kp > 0 and (pid.kd == 0 or pid.kp / pid.kd >= wc_target / 5)
            if loop in fixed or (stiff and pm >= pm_deg - 2.0 and gm >= min_gain_margin):
                break
        out.append(LoopDesign(loop, pid, wc, pm, gm))
    return out


REFERENCES = ("hover", "lissajous")


def _family(sc: Scenario, duration: float, references=REFERENCES):
    """The scenarios a gain set is scored on: each reference (by default hover and a Lissajous),
    with and without wind."""
    base = sc.replace(simulation=dataclasses.replace(sc.simulation, duration=duration))
    out = []
    for kind in references:
        for wind in (False, True):
            out.append(override(override(base, "reference.kind", kind), "wind.enabled", wind))
    return out


def score(sc_family, gains_list: list[Gains], seeds) -> np.ndarray:
    """Cost of each gain set, (n,): the geometric mean over the family and seeds of the Table 4
    error (mean 3D error over the final 75 %), so that calm and windy cases weigh alike; a run
    that diverges counts as 10 m."""
    n = len(gains_list)
    seeds = np.asarray(list(seeds))
    k = len(seeds)
    arr = {a: np.repeat(np.array([[getattr(getattr(g, lp), a) for lp in LOOPS]
                                  for g in gains_list]), k, axis=0) for a in ("kp", "ki", "kd")}
    total = np.zeros(n)
    for sc in sc_family:
        res = run_flight(sc, np.tile(seeds, n), gains=arr)
        r = res.recording
        for i in range(n * k):
            if res.status[i].ok:
                e = tracking_metrics(r.t, r.pos[:, i], r.pos_ref[:, i], sc.metrics)["mean_error"]
            else:
                e = 10.0
            total[i // k] += math.log(e) / (k * len(sc_family))
    return np.exp(total)


def tune(sc: Scenario, *, seed: int = 0, seeds_per_candidate: int = 3, candidates: int = 16,
         rounds: int = 3, duration: float = 40.0, bandwidth: dict | None = None,
         baseline: Scenario | None = None, references=REFERENCES, refine_spread: float = 0.4,
         cycles: int = 1, progress=None, log=print) -> dict:
    """Tune all six loops for the scenario's vehicle. Returns gains, costs and loop designs.

    baseline: the scenario whose cost is reported as "before" (default: sc with its gains).
    references: the reference kinds of the scoring family (each calm and windy); ("hover",)
      scores station keeping alone, which is what a vehicle holding over a deck needs.
    refine_spread: the joint refinement scales the z, attitude and yaw loops by up to
      exp(+-refine_spread).
    cycles: outer search then joint refinement, repeated; each later cycle searches the outer
      loops again on the refined inner loops (slow vehicles, whose best outer gains depend on
      how fast the refined attitude loop has become).
    """
    rng = np.random.default_rng(seed)
    inner = tune_inner(sc, bandwidth)
    g0 = sc.controller.gains
    kw = {d.loop: d.gains for d in inner}
    family = _family(sc, duration, references)
    seeds = np.arange(seed, seed + seeds_per_candidate)
    # outer loop start: crossover near a third of the attitude bandwidth, 60 deg margin, on
    # x'' = g theta
    g = model_mod.gravity(model_mod.load(sc.vehicle, with_deck=False).model)
    wo = inner[1].bandwidth / 3 if math.isfinite(inner[1].bandwidth) else 2.0
    kp0 = wo ** 2 * math.cos(math.radians(60)) / g
    kd0 = wo * math.sin(math.radians(60)) / g
    centre = np.log(np.array([kp0, kp0 * wo / 3, kd0]))
    spread0 = np.log(8.0)   # each cycle's first round: gains within a factor 8 of the centre

    def gains_of(x):
        pid = PID(kp=float(x[0]), ki=float(x[1]), kd=float(x[2]))
        return dataclasses.replace(g0, x=pid, y=pid, **kw)

    base = baseline or sc
    before = float(score(_family(base, duration, references), [base.controller.gains],
                         seeds)[0])
    log(f"cost with the scenario's gains: {before:.4f} m (geometric mean of the mean 3D error, "
        f"{' and '.join(references)} with and without wind, {seeds_per_candidate} seeds, "
        f"{duration:g} s)")
    best_x, best_cost = np.exp(centre), float("inf")

    def scaled(f):
        def s(p):
            return PID(kp=float(p.kp * f), ki=float(p.ki * f), kd=float(p.kd * f))
        return s

    for c in range(cycles):
        if c:
            log(f"  cycle {c + 1}/{cycles}: outer loops again on the refined inner loops")
        spread = spread0
        for r in range(rounds):
            xs = [np.exp(centre)] + [np.exp(centre + rng.uniform(-spread, spread, 3))
                                      for _ in range(candidates - 1)]
            costs = score(family, [gains_of(x) for x in xs], seeds)
            j = int(np.argmin(costs))
            if costs[j] < best_cost:
                best_cost, best_x = float(costs[j]), xs[j]
            centre = np.log(best_x)
            spread *= 0.5
            if progress:
                progress(c * rounds + r + 1, cycles * rounds)
            log(f"  round {r + 1}/{rounds}: best cost {best_cost:.4f} m "
                f"(x, y: kp {best_x[0]:.3f}, ki {best_x[1]:.4f}, kd {best_x[2]:.3f})")
        tuned = gains_of(best_x)
        # joint refinement: scale the z, attitude and yaw loops together around the design
        factors = [np.ones(3)] + [np.exp(rng.uniform(-refine_spread, refine_spread, 3))
                                  for _ in range(candidates - 1)]
        sets = [dataclasses.replace(tuned, z=scaled(f[0])(tuned.z),
                                    theta=scaled(f[1])(tuned.theta),
                                    phi=scaled(f[1])(tuned.phi), psi=scaled(f[2])(tuned.psi))
                for f in factors]
        costs = score(family, sets, seeds)
        j = int(np.argmin(costs))
        if costs[j] < best_cost:
            best_cost, tuned = float(costs[j]), sets[j]
        log(f"  joint refinement (z, attitude, yaw scaled by {np.round(factors[j], 3).tolist()}): "
            f"cost {best_cost:.4f} m")
        kw = {lp: getattr(tuned, lp) for lp in INNER}   # the next cycle's inner loops
    return {"gains": tuned, "cost_before": before, "cost_after": best_cost,
            "inner": inner_margins(sc, tuned)}


def inner_margins(sc: Scenario, gains: Gains) -> list[LoopDesign]:
    """Crossover and margins that the inner loops of a gain set reach on the linearisation."""
    w, responses = loop_responses(sc)
    wf = sc.controller.derivative_filter
    return [LoopDesign(lp, getattr(gains, lp), *margins(responses[lp], w, getattr(gains, lp), wf))
            for lp in INNER]


def gains_yaml(g: Gains, header: str) -> str:
    import yaml

    body = {"controller": {"gains": {lp: {"kp": float(getattr(g, lp).kp),
                                          "ki": float(getattr(g, lp).ki),
                                          "kd": float(getattr(g, lp).kd)} for lp in LOOPS}}}
    return "".join(f"# {line}\n" for line in header.splitlines()) + yaml.safe_dump(
        body, sort_keys=False)

