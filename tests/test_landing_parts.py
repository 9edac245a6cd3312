"""The landing's pieces alone: descent planner, estimator, guards, phase table, deck drive, and
the loop's contract. Fast: no full landing."""

import math
import os

import numpy as np
import pytest

from mjlander import config
from mjlander.core.contract import Ends, ExitStatus, Task
from mjlander.sim import loop
from mjlander.sim.deck import Deck
from mjlander.tasks.landing import phases, planner
from mjlander.tasks.landing.estimator import (
    amplitude_gain,
    heave_phase_amplitude,
    update_amplitude,
    update_sink_rate,
)
from mjlander.tasks.landing.guidance import LANDING_PARAMS
from mjlander.tasks.path import PathTask


@pytest.fixture(scope="module")
def table5():
    from tests.conftest import SCENARIOS

    return config.load_scenario(SCENARIOS / "ship_landing.yaml")


# --- planner ---------------------------------------------------------------------------------
def test_hermite_meets_its_end_conditions():
    T, p0, v0, p1, v1 = 4.0, 20.0, 0.0, 3.0, -1.0
    assert planner.hermite(0.0, T, p0, v0, p1, v1)[:2] == pytest.approx((p0, v0))
    assert planner.hermite(T, T, p0, v0, p1, v1)[:2] == pytest.approx((p1, v1))
    # the velocity is the position's derivative
    h = 1e-6
    p_a, v_mid, _ = planner.hermite(1.3, T, p0, v0, p1, v1)
    p_b = planner.hermite(1.3 + h, T, p0, v0, p1, v1)[0]
    assert (p_b - p_a) / h == pytest.approx(v_mid, rel=1e-5)


@pytest.mark.parametrize("drop, v_end, v_max", [(15.0, 1.0, 2.0), (3.0, 0.5, 5.0),
                                                (40.0, 1.0, 1.5)])
def test_entry_duration_is_the_shortest_grid_duration_within_the_limits(drop, v_end, v_max):
    T = planner.entry_duration(drop, v_end, v_max)

    def within(T):
        s = np.linspace(0.0, T, 2001)
        va = np.array([planner.hermite(x, T, drop, 0.0, 0.0, -v_end)[1:] for x in s])
        return (np.abs(va[:, 0]) <= v_max + 1e-9).all() and \
            (np.abs(va[:, 1]) <= planner.DESCENT_ACCEL_MAX + 1e-9).all()

    assert within(T)
    assert (T - planner.PLAN_GRID_START) / planner.PLAN_GRID_STEP == pytest.approx(
        round((T - planner.PLAN_GRID_START) / planner.PLAN_GRID_STEP))
    if T > planner.PLAN_GRID_START:
        assert not within(T - planner.PLAN_GRID_STEP)


def test_next_crest_is_the_first_crest_after_the_lead():
    w, t, lead = 0.75, 10.0, 7.0
    for theta in np.linspace(-math.pi, math.pi, 13):
        crest = planner.next_crest(t, theta, w, lead)
        phase_then = theta + w * (crest - t)
        assert math.sin(phase_then) == pytest.approx(1.0, abs=1e-12)
        assert crest >= t + lead - 1e-9
        assert crest - 2 * math.pi / w < t + lead


def test_descent_plan_and_profile_meet_the_crest_at_touchdown_speed():
    t, w, hold_z, clear, tds, final, vmax = 100.0, 0.75, 23.0, 0.5, 1.0, 1.0, 2.0
    T1, crest, start, z_contact = planner.plan_descent(t, 8.0, 0.3, w, hold_z, clear, tds,
                                                       final, vmax, False)
    assert z_contact == pytest.approx(8.5)
    assert crest - start == pytest.approx(T1 + final)
    assert start >= t
    # from rest (a cubic starts with a step in acceleration, within the 1 m/s^2 limit)
    z0, v0, a0 = planner.descent_profile(0.0, T1, hold_z, z_contact, tds, final)
    assert (z0, v0) == pytest.approx((hold_z, 0.0), abs=1e-12)
    assert abs(a0) <= planner.DESCENT_ACCEL_MAX
    z_end, v_end, _ = planner.descent_profile(T1 + final, T1, hold_z, z_contact, tds, final)
    assert (z_end, v_end) == pytest.approx((z_contact, -tds))
    # continuous at the end of the cubic
    a = planner.descent_profile(T1 - 1e-9, T1, hold_z, z_contact, tds, final)[:2]
    b = planner.descent_profile(T1 + 1e-9, T1, hold_z, z_contact, tds, final)[:2]
    assert a == pytest.approx(b, abs=1e-6)


# --- estimator -------------------------------------------------------------------------------
def test_heave_phase_and_amplitude_of_a_sinusoid():
    A, w = 5.0, 0.75
    for theta in np.linspace(-3.0, 3.0, 7):
        got = heave_phase_amplitude(A * math.sin(theta), A * w * math.cos(theta), w)
        assert got == pytest.approx((theta, A))


@pytest.mark.parametrize("dt", [0.005, 0.01, 0.02])
def test_amplitude_average_keeps_its_time_constant_at_any_control_period(dt):
    est = update_amplitude(math.nan, 0.0, 0.0, 1.0, amplitude_gain(dt))   # first: 0
    for _ in range(int(round(3.0 / dt))):   # one time constant of a step to 1 m
        est = update_amplitude(est, 1.0, 0.0, 1.0, amplitude_gain(dt))
    assert est == pytest.approx(1.0 - math.exp(-1.0), rel=1e-9)


def test_sink_rate_filter_follows_a_steady_descent():
    vz, z = 0.0, 10.0
    for _ in range(500):
        prev, z = z, z - 0.01
        vz = update_sink_rate(vz, prev, z, 0.01, 1.0 - math.exp(-0.05), True)
    assert vz == pytest.approx(-1.0, rel=1e-6)
    assert update_sink_rate(0.3, 0.0, 5.0, 0.01, 0.5, False) == 0.3   # first step: held


# --- guards and the phase table ----------------------------------------------------------------
def _params(sc):
    prm = np.zeros(1, LANDING_PARAMS)[0]
    c = sc.landing
    for k in ("touchdown_speed", "abort_error", "abort_height", "abort_speed",
              "decision_error"):
        prm[k] = getattr(c, k)
    return prm


def test_flight_guards(table5):
    assert phases.arrived(0.04, 0.1) and not phases.arrived(0.06, 0.1)
    assert not phases.arrived(0.04, 0.3)
    assert phases.steady(2.0, 2.0, True) and not phases.steady(1.9, 2.0, True)
    assert not phases.steady(5.0, 2.0, False) and not phases.steady(-math.inf, 2.0, True)
    assert phases.drifted(False) and not phases.drifted(True)
    assert phases.due(10.0, 10.0) and not phases.due(9.99, 10.0)
    assert phases.climbed(23.0, 23.0) and not phases.climbed(22.9, 23.0)
    c = table5.landing
    prm = _params(table5)
    fine = dict(herr=0.0, z=10.0, zr=10.0, t=1.0, crest=2.0, deck_vz=0.0, height=5.0, sink=0.5)
    assert not phases.abort(**fine, params=prm)
    for change in (dict(herr=c.abort_error * 1.01), dict(zr=10.0 + c.abort_error * 1.01),
                   dict(t=3.0, deck_vz=-1.01 * c.touchdown_speed),
                   dict(height=c.abort_height * 0.9, sink=c.abort_speed * 1.01),
                   dict(height=c.abort_height * 0.9, herr=c.decision_error * 1.01)):
        assert phases.abort(**dict(fine, **change), params=prm), change
    # past the crest with the deck still rising, or sinking fast but above the decision height
    assert not phases.abort(**dict(fine, t=3.0, deck_vz=0.5), params=prm)
    assert not phases.abort(**dict(fine, sink=c.abort_speed * 2), params=prm)


def test_the_deck_guards_land_once_grounded_and_lock_after_the_delay():
    nan, inf = math.nan, math.inf
    L = phases.LANDED
    # touchdown -> landed: once the monitor's grounded_at is set, for a live simulation only
    assert phases.grounded(True, 12.3, phases.TOUCHDOWN)
    assert not phases.grounded(True, nan, phases.TOUCHDOWN)
    assert not phases.grounded(False, 12.3, phases.TOUCHDOWN)
    assert not phases.grounded(True, 12.3, L)            # already landed
    # landed -> locked: grounded for lock_delay, once
    assert phases.lock_due(True, L, nan, 0.5, 0.5)
    assert not phases.lock_due(True, L, nan, 0.49, 0.5)
    assert not phases.lock_due(True, L, 13.0, 0.7, 0.5)    # engaged already
    assert not phases.lock_due(True, phases.TOUCHDOWN, nan, inf, 0.5)
    # the row forms: grounded for t - grounded_at, 0 before
    out = np.zeros(3, bool)
    alive = np.array([True, True, False])
    phase = np.array([L, L, L])
    n = phases.lock_due_rows(alive, phase, np.full(3, nan), np.array([10.0, nan, 10.0]), 10.5,
                             0.5, out)
    assert n == 1 and out.tolist() == [True, False, False]
    n = phases.grounded_rows(alive, np.array([1.0, nan, 1.0]), np.array([5, 5, 5]), out)
    assert n == 1 and out.tolist() == [True, False, False]


def test_phase_table_names_real_guards_and_covers_every_phase():
    from mjlander.tasks.landing import contact

    entered = {tr.target for tr in phases.TRANSITIONS}
    assert entered == set(phases.Phase) - {phases.Phase.APPROACH}
    for tr in phases.TRANSITIONS:   # every guard a compiled kernel, none inline in the task
        guard = getattr(phases, tr.guard, None) or getattr(contact, tr.guard)
        assert hasattr(guard, "py_func") or os.environ.get("NUMBA_DISABLE_JIT") == "1", tr
    assert [p.key for p in phases.Phase][4] == "go_around"
    assert phases.Phase.GO_AROUND.title == "go-around"


# --- deck ---------------------------------------------------------------------------------------
def test_deck_drive_writes_the_ships_state_into_the_active_simulations_only(table5):
    sim = loop.BatchSim(table5, [0, 1])
    deck = Deck(table5, [0, 1], sim.variation)
    deck.bind(sim.plant, sim.qpos, sim.qvel, sim.qfrc_applied, sim.active)
    deck.ship.advance(3.0)
    sim.active[1] = False
    before = sim.qpos[1].copy()
    deck.drive()
    st = deck.state()
    p = sim.plant
    a, v = p.deck_qpos_adr, p.deck_qvel_adr
    np.testing.assert_array_equal(sim.qpos[0, a:a + 3], st.pos[0])
    assert sim.qpos[0, a + 3] == st.yaw[0]
    np.testing.assert_array_equal(sim.qvel[0, v:v + 3], st.vel[0])
    assert sim.qvel[0, v + 3] == st.yaw_rate[0]
    mass = p.model.body_mass[p.deck]
    np.testing.assert_allclose(sim.qfrc_applied[0, v:v + 3], mass * st.acc[0], rtol=1e-15)
    np.testing.assert_array_equal(sim.qpos[1], before)


# --- the loop's contract -------------------------------------------------------------------------
def test_a_task_must_give_a_setpoint():
    class NoSetpoint(Task):
        pass

    with pytest.raises(TypeError):
        NoSetpoint()


def test_the_loop_calls_the_hooks_in_order_and_ends_what_a_task_asks(table5):
    from tests.conftest import SCENARIOS

    sc = config.load_scenario(SCENARIOS / "hover.yaml")
    sc = config.override(sc, "simulation.duration", 0.05)
    calls = []

    class Probe(PathTask):
        def allocate(self, sim, nrec):
            calls.append(("allocate", nrec))

        def setpoint(self, t, obs, ends):
            calls.append(("setpoint", round(t, 3)))
            return super().setpoint(t, obs, ends)

        def shape_command(self, t, cmd):
            calls.append(("shape_command", round(t, 3)))

        def before_step(self, t, sim):
            calls.append(("before_step", round(t, 3)))

        def after_step(self, t, sim, ends):
            calls.append(("after_step", round(t, 3)))
            if t > 0.025:
                ends.add(np.array([True, False]), ExitStatus.CRASHED, "probe")

        def finalize(self, sim, ends):
            calls.append(("finalize",))

    sim = loop.BatchSim(sc, [0, 1])
    res = sim.run(Probe(sc, 2))
    assert calls[:6] == [("allocate", 6), ("setpoint", 0.0), ("shape_command", 0.0),
                         ("before_step", 0.0), ("after_step", 0.01), ("setpoint", 0.01)]
    assert calls[-1] == ("finalize",)
    assert res.status[0] == ExitStatus.CRASHED and res.reason[0] == "probe"
    assert res.end_step[0] == 2     # ended after its third control step (t = 0.03 s)
    assert res.status[1] == ExitStatus.COMPLETED


def test_a_task_sees_the_batch_through_the_physics_view_not_the_loop(table5):
    from mjlander.sim.physics import Physics
    from mjlander.tasks.landing.task import ShipLanding

    seen = {}

    class Look(ShipLanding):
        def allocate(self, physics, nrec):
            super().allocate(physics, nrec)
            seen["allocate"] = physics

        def plan_step(self, t, physics, k):
            seen["plan_step"] = physics
            return super().plan_step(t, physics, k)

    sc = config.override(table5, "simulation.duration", 0.05)
    sim = loop.BatchSim(sc, [0, 1])
    sim.run(Look(sc, sim.seeds, sim.variation))
    physics = seen["allocate"]
    assert seen["plan_step"] is physics and isinstance(physics, Physics)
    # MuJoCo's state as the batch's own bindings, the loop's mask, the world's deck
    assert np.shares_memory(physics.qpos, sim.qpos) and physics.active is sim.active
    assert physics.deck is sim.deck and physics.recording is sim.recording
    # and nothing of the loop: no stepping, no ending, no controller, wind or batch
    for name in ("step", "finish", "end", "run", "controller", "wind", "batch", "sensors"):
        assert not hasattr(physics, name), name


def test_ends_keeps_the_first_reason_and_the_alive_mask():
    active = np.array([True, True, False])
    ends = Ends(active)
    ends.add(np.array([True, False, True]), ExitStatus.TIPPED_OVER, "a")
    ends.add(np.array([True, True, False]), ExitStatus.SLID_OFF, "b")
    assert [(m.tolist(), s, r) for m, s, r in ends.items] == [
        ([True, False, False], ExitStatus.TIPPED_OVER, "a"),
        ([False, True, False], ExitStatus.SLID_OFF, "b")]
    assert not ends.alive.any()
    ends.clear()
    assert ends.alive.tolist() == [True, True, False]


def test_the_commit_profile_meets_the_deck_at_touchdown_speed_without_acceleration():
    from mjlander.tasks.landing.tracking import COMMIT_SHAPE, _commit_profile, _rest_to_rest

    h1, v = 2.0, 1.0
    T = COMMIT_SHAPE * h1 / v
    assert _commit_profile(0.0, T, h1, v) == pytest.approx((h1, 0.0, (2 * T * v - 6 * h1) / T**2))
    h, dh, ddh = _commit_profile(T, T, h1, v)
    assert h == pytest.approx(0.0, abs=1e-12) and dh == pytest.approx(-v)
    assert ddh == pytest.approx(0.0, abs=1e-12)       # COMMIT_SHAPE 1.5: no acceleration left
    # never faster than touchdown_speed on the way, and on at it after T
    for tau in np.linspace(0.0, T, 31):
        assert -v - 1e-12 <= _commit_profile(tau, T, h1, v)[1] <= 1e-12
    assert _commit_profile(T + 0.5, T, h1, v) == pytest.approx((-0.5 * v, -v, 0.0))
    # the descent to decision height: rest to rest, then held
    assert _rest_to_rest(10.0, 8.0, 18.0, 2.0) == (2.0, 0.0, 0.0)
    assert _rest_to_rest(4.0, 8.0, 18.0, 2.0)[0] == pytest.approx(10.0)


def test_a_finished_landing_batch_is_freed_at_once_not_by_the_cycle_collector(table5):
    # a reference cycle through the loop (the wind's deck once held the loop) kept every
    # chunk's recording until a full collection: a worker grew ~170 MiB a chunk of 256
    import gc
    import weakref

    from mjlander.tasks import task_for

    sc = config.override(table5, "simulation.duration", 0.05)
    gc.collect()
    gc.disable()
    try:
        sim = loop.BatchSim(sc, [0, 1])
        task = task_for(sc, sim)
        res = sim.run(task, lean=True)
        refs = [weakref.ref(sim), weakref.ref(sim.physics), weakref.ref(sim.deck)]
        del sim, task, res
        assert [r() is None for r in refs] == [True, True, True]
    finally:
        gc.enable()
