"""Ship landing: deck motion carries the vehicle, contact forces, touchdown report vs the paper."""

import math

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.app import cli
from mjlander.core.geometry import euler_to_quat, tilt
from mjlander.sim import loop
from mjlander.tasks import landing
from mjlander.tasks.landing.phases import DESCEND, TRANSITIONS, Phase
from mjlander.tasks.landing.touchdown import deck_frame


@pytest.fixture(scope="module")
def table5():
    from tests.conftest import SCENARIOS

    return config.load_scenario(SCENARIOS / "ship_landing.yaml")


@pytest.fixture(scope="module")
def near_start(table5):
    """The Table 5 landing started 30 m aft and 10 m abeam of the spot, 120 s: a short one."""
    sc = config.override(table5, "ship.start", [30.0, 10.0])
    return config.override(sc, "simulation.duration", 120.0)


class Parked(landing.ShipLanding):
    """Vehicle standing on the landing spot, motors off; lock at lock_at (s) if given."""

    def __init__(self, sc, seeds, lock_at=None):
        super().__init__(sc, seeds)
        self.lock_at = lock_at
        self.spot_xy = []

    def allocate(self, sim, nrec):
        super().allocate(sim, nrec)
        st = self.deck.ship.state()
        p = sim.plant
        a = p.qpos_adr
        sim.qpos[:, a:a + 3] = st.pos + [0.0, 0.0, self.clearance - 0.06]
        sim.qpos[:, a + 3:a + 7] = euler_to_quat(0.0, 0.0, st.yaw)
        sim.qvel[:, p.qvel_adr:p.qvel_adr + 3] = st.vel
        sim.qvel[:, p.qvel_adr + 5] = st.yaw_rate
        sim.forward()

    def setpoint(self, t, obs, ends):
        sp = super().setpoint(t, obs, ends)
        self.phase[:] = landing.Phase.LANDED
        return sp

    def shape_command(self, t, cmd):
        cmd.u[:] = 0.0

    def after_step(self, t, sim, ends):
        st = self.deck.ship.state()   # the loop has moved the ship on to t
        self.spot_xy.append(deck_frame(sim.pos, st.pos, st.yaw).copy())
        if self.lock_at is not None and abs(t - self.lock_at) < 1e-9:
            self.lock.engage(np.arange(self.n))

    def finalize(self, sim, ends):
        pass


def parked_run(sc, duration, lock_at=None, *, batch=None):
    sc = sc.replace(simulation=config.Simulation(duration=duration),
                    wind=config.Wind(enabled=False))
    sim = loop.BatchSim(sc, [0])
    task = Parked(sc, [0], lock_at)
    res = sim.run(task)
    if batch is not None:   # the test reads MuJoCo's data itself
        batch.append(sim)
    return res, task, np.array(task.spot_xy)[:, 0]


@pytest.mark.slow
def test_parked_vehicle_moves_with_the_turning_heaving_deck_and_the_lock_holds_it(table5):
    res, task, xy = parked_run(table5, 70.0, lock_at=10.0)
    assert res.status[0] == loop.ExitStatus.COMPLETED, res.reason[0]
    assert np.isfinite(xy).all()
    before = xy[: int(10.0 / 0.01)]
    after = xy[int(10.0 / 0.01):]
    # the deck moves 15 m/s, turns 2 deg/s and heaves +-5 m: the vehicle stays on its spot
    assert np.abs(before - before[0]).max() < 0.1
    assert np.abs(after - after[0]).max() < 0.01
    assert tilt(res.recording.quat[-1, 0]) < math.radians(5)


def test_contact_force_on_a_still_deck_equals_weight(table5):
    still = table5.replace(ship=config.Ship(speed=0.0, turn_rate_deg=0.0, wave_amplitude=0.0))
    batch = []
    res, task, xy = parked_run(still, 3.0, batch=batch)
    sim = batch[0]
    touch = task.physics.sensordata[0, sim.plant.touch_adr].sum()
    weight = table5.vehicle.mass * 9.81
    assert touch == pytest.approx(weight, rel=0.01)
    # the same force from mj_contactForce over the gear-deck contacts
    m, d = sim.batch.get_model(0), sim.batch.get_data(0)
    mujoco.mj_forward(m, d)
    f6 = np.zeros(6)
    total = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        if sim.plant.deck_geom in (c.geom1, c.geom2):
            mujoco.mj_contactForce(m, d, i, f6)
            total += f6[0]
    assert total == pytest.approx(weight, rel=0.01)


@pytest.fixture(scope="module")
def gentle(table5):
    res, task = landing.run_landing(table5, [3])
    return task.report(0, res.status[0], res.reason[0])


@pytest.mark.slow
def test_table5_landing_beats_the_papers_touchdown(gentle):
    # paper: 0.110 m position error, 0.963 m/s for a 1 m/s target
    assert gentle["success"], gentle["reason"]
    assert gentle["position_error"] < 0.110
    assert abs(gentle["relative_vertical_speed"] - 1.0) <= 0.037
    assert abs(gentle["deck_vertical_speed"]) < 0.5          # at a crest
    assert gentle["load_factor"] < 3.0
    assert gentle["bounces"] == 0 and not gentle["tipped_over"] and not gentle["slid_off"]
    assert gentle["settled"] and gentle["settle_time_after_contact"] <= 5.0
    phases = [p["phase"] for p in gentle["phases"]]
    assert phases == ["approach", "align", "hold", "descend", "touchdown", "landed", "locked"]


@pytest.mark.slow
def test_flight_physics_far_above_the_deck_changes_nothing_measurable(near_start):
    # far above the deck the loop switches MuJoCo's collision detection off (it could find no
    # contact there: bit-identical) and, by default, the legs' joint limits (a leg floats ~1e-6 m
    # about its unloaded stop instead of resting on it)
    # at the reference physics step in flight too (the multi-rate step has its own test)
    sc = config.override(near_start, "simulation.flight_timestep",
                         near_start.simulation.timestep)
    runs = {}
    for cull in ("contact", "off", "full"):
        res, task = landing.run_landing(config.override(sc, "simulation.flight_physics", cull),
                                        [0, 5])
        runs[cull] = (res, task, [task.report(i, res.status[i], res.reason[i]) for i in range(2)])
    legs = task.physics.plant.leg_qpos_adr
    (on, task_on, rep_on), (off, task_off, rep_off) = runs["contact"], runs["off"]
    assert all(s == loop.ExitStatus.LANDED for s in on.status), on.reason
    steps = int((on.end_step + 1).sum())
    assert 0.5 * steps < task_on.culled < steps and task_off.culled == 0
    a, b = on.recording.arrays(), off.recording.arrays()
    assert a["contact_force"].max() > 0.5 * sc.vehicle.mass * 9.81   # the deck was touched
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k
    assert rep_on == rep_off
    full, _, rep_full = runs["full"]
    q_legs = full.recording.qpos[: int(20.0 / 0.01), :, legs]
    assert np.abs(q_legs).max() < 1e-5       # in flight, the legs stay extended
    for r, q in zip(rep_full, rep_off):
        assert r["status"] == q["status"] and r["first_contact_time"] == q["first_contact_time"]
        assert abs(r["position_error"] - q["position_error"]) < 1e-6
        assert abs(r["relative_vertical_speed"] - q["relative_vertical_speed"]) < 1e-6
        assert abs(r["peak_normal_force"] - q["peak_normal_force"]) < 1.0


@pytest.mark.slow
def test_hard_descent_is_reported_as_failed_with_a_higher_peak_force(table5, gentle):
    hard = config.override(table5, "landing.touchdown_speed", 4.0)
    hard = config.override(hard, "landing.max_descent_speed", 5.0)
    hard = config.override(hard, "landing.abort_speed", 10.0)
    res, task = landing.run_landing(hard, [3])
    rep = task.report(0, res.status[0], res.reason[0])
    assert not rep["success"]
    assert "touchdown too hard" in rep["reason"]
    assert rep["relative_vertical_speed"] > 2.0
    assert rep["peak_normal_force"] > gentle["peak_normal_force"]


def test_land_cli_rejects_a_scenario_without_a_ship(scenario_dir, capsys):
    assert cli.main(["land", str(scenario_dir / "hover.yaml")]) == 2
    assert "needs 'ship' and 'landing'" in capsys.readouterr().err


@pytest.mark.slow
def test_default_gear_keeps_a_2_m_s_touchdown_under_3_g(table5):
    fast = config.override(table5, "landing.touchdown_speed", 2.0)
    fast = config.override(fast, "landing.abort_speed", 5.0)
    res, task = landing.run_landing(fast, [3])
    rep = task.report(0, res.status[0], res.reason[0])
    assert rep["relative_vertical_speed"] == pytest.approx(2.0, abs=0.1)
    assert rep["load_factor"] < 3.0
    assert rep["success"], rep["reason"]


@pytest.mark.slow
def test_table5_landing_with_the_mjlander_profile_meets_the_targets(scenario_dir):
    sc = config.load_scenario(scenario_dir / "ship_landing.yaml", profile="mjlander")
    res, task = landing.run_landing(sc, [8])
    rep = task.report(0, res.status[0], res.reason[0])
    assert rep["success"], rep["reason"]
    assert rep["position_error"] < 0.110
    assert abs(rep["relative_vertical_speed"] - 1.0) <= 0.037
    assert abs(rep["deck_vertical_speed"]) < 0.5


@pytest.mark.slow
def test_off_the_spot_below_the_decision_height_goes_around(table5):
    # seed 3 descends about 6 cm off the spot: with a 2 cm decision error it must go around
    # near the deck instead of touching down (and, allowed no go-around, give up)
    sc = config.override(table5, "landing.decision_error", 0.02)
    sc = config.override(sc, "landing.max_go_arounds", 0)
    res, task = landing.run_landing(sc, [3])
    assert res.status[0] == loop.ExitStatus.ABORTED, res.reason[0]
    names = [p for p, _ in task.phase_log[0]]
    assert names[-2:] == ["descend", "go_around"]
    k = round(task.phase_log[0][-1][1] / sc.simulation.control_period)
    r = res.recording
    assert r.pos[k, 0, 2] - r.extra["deck_pos"][k, 0, 2] < sc.landing.abort_height + 1.0
    assert not (r.extra["contact_force"][:k + 1, 0] > 0).any()


@pytest.mark.slow
def test_heavy_vehicle_lands_directly_after_a_go_around_and_after_a_missed_crest(scenario_dir):
    # J = diag(14, 14, 28) kg m^2, 0.1 s motor lag, tuned gains, disturbance observer and a
    # 0.45 m decision error: seed 2 lands on its first descent, seed 7 goes around once (a gust
    # below the decision height) and lands on a later crest; seed 24's slow height loop arrives
    # 0.15 m above its first crest and misses it: without the missed-crest go-around it went on
    # descending and the rising deck hit it 6 s later at 4.8 m/s
    sc = config.load_scenario(scenario_dir / "ship_landing_heavy.yaml")
    res, task = landing.run_landing(sc, [2, 7, 24])
    reps = [task.report(i, res.status[i], res.reason[i]) for i in range(3)]
    for rep in reps:
        assert rep["success"], rep["reason"]
        assert rep["position_error"] < 0.45
        assert abs(rep["relative_vertical_speed"] - 1.0) < 0.5
    assert reps[0]["go_arounds"] == 0
    assert reps[1]["go_arounds"] >= 1
    assert reps[1]["first_contact_time"] > reps[0]["first_contact_time"] + 20.0
    # seed 24: the first go-around starts just after the planned crest with the deck already
    # falling away faster than the 1 m/s descent (as measured, 0.02 m/s noise; the true deck
    # speed of the recorded step may be a little below), before any contact
    log = task.phase_log[2]
    t_ga = next(t for p, t in log if p == "go_around")
    k = round(t_ga / sc.simulation.control_period)
    r = res.recording
    assert 130.0 < t_ga < 136.0
    assert r.extra["deck_vel"][k, 2, 2] < -0.95 * sc.landing.touchdown_speed
    assert not (r.extra["contact_force"][:k + 1, 2] > 0).any()
    assert reps[2]["go_arounds"] >= 1
    # every phase change of these landings (go-arounds and a missed crest among them) is an edge
    # of the phase machine's table
    edges = {(src, tr.target) for tr in TRANSITIONS for src in tr.sources}
    for i in range(3):
        keys = [Phase[p.upper()] for p, _ in task.phase_log[i]]
        assert set(zip(keys, keys[1:])) <= edges, task.phase_log[i]


class CutShort(landing.ShipLanding):
    """Ends simulation 0 (as if it had diverged) 2 s into its descent."""

    def after_step(self, t, sim, ends):
        super().after_step(t, sim, ends)
        if sim.active[0] and self.phase[0] == DESCEND and t > self.plan_start[0] + 2.0:
            ends.add(np.arange(self.n) == 0, loop.ExitStatus.DIVERGED, "cut short")
            self.at_end = (self.go_arounds[0], self.plan_crest[0], list(self.phase_log[0]))


@pytest.mark.slow
def test_a_simulation_that_ended_mid_descent_keeps_its_landing_state_while_the_batch_flies_on(
        near_start):
    # its frozen vehicle drifts off the moving deck in the landing logic's eyes: that must not
    # count go-arounds, replan or log phases for it (its report would differ from a run alone)
    sc = near_start
    seeds = [4, 5]
    sim = loop.BatchSim(sc, seeds)
    task = CutShort(sc, seeds, sim.variation)
    res = sim.run(task)
    assert res.status[0] == loop.ExitStatus.DIVERGED and res.reason[0] == "cut short"
    assert res.status[1] == loop.ExitStatus.LANDED, res.reason[1]
    assert res.end_step[1] > res.end_step[0] + 500      # the batch flew on for 5 s or more
    assert (task.go_arounds[0], task.plan_crest[0], task.phase_log[0]) == task.at_end
    alone, alone_task = landing.run_landing(sc, [5])
    assert task.report(1, res.status[1], res.reason[1]) == \
        alone_task.report(0, alone.status[0], alone.reason[0])


def test_a_ship_faster_than_the_vehicle_ends_early_as_cannot_close(table5):
    # the vehicle tops out near 29 m/s here, and at 35 m/s the 2 deg/s turn asks for more than
    # the approach's 1 m/s^2: it never closes
    sc = config.override(table5, "ship.speed", 35.0)
    res, task = landing.run_landing(sc, [0])
    t_end = float(res.recording.t[res.end_step[0]])
    assert res.status[0] == loop.ExitStatus.ABORTED
    assert res.reason[0].startswith("cannot close on the ship")
    # patience: 30 s + 2 (35 + 8) m/s / 1 m/s^2 = 116 s without coming 1 m closer, not 600 s
    assert t_end < 300.0
    assert not task.report(0, res.status[0], res.reason[0])["success"]


def test_a_deck_that_hardly_heaves_is_landed_on_without_waiting_for_a_crest(table5):
    # A w = 5 m x 0.001 rad/s = 5 mm/s: the next crest is ~26 min away; the descent starts as
    # soon as the vehicle holds over the spot
    sc = config.override(table5, "ship.wave_frequency", 0.001)
    res, task = landing.run_landing(sc, [0])
    rep = task.report(0, res.status[0], res.reason[0])
    assert rep["success"], rep["reason"]
    phases = dict((p["phase"], p["t"]) for p in rep["phases"])
    assert phases["descend"] - phases["hold"] < 0.05
    assert rep["first_contact_time"] - phases["descend"] < 40.0
    assert abs(rep["relative_vertical_speed"] - sc.landing.touchdown_speed) < 0.2


def test_without_lag_compensation_the_vehicle_lands_ahead_of_the_spot(table5):
    # the paper's landing taken literally: the measured spot as the setpoint, the profile not
    # delayed; the 13 rad/s position filter's lag (1/13 s at 15 m/s: ~1.1 m) moves the vehicle
    # forward along the ship's track, which our compensation removes
    reps = {}
    for comp in ("lag", "none"):
        sc = config.override(table5, "landing.compensation", comp)
        res, task = landing.run_landing(sc, [3])
        reps[comp] = task.report(0, res.status[0], res.reason[0])
    fwd = {k: r["position_error_deck_xy"][0] for k, r in reps.items()}
    assert abs(fwd["lag"]) < 0.15 and fwd["none"] > 0.3
    assert reps["none"]["position_error"] > 3 * reps["lag"]["position_error"]


def test_without_the_deck_lock_creep_is_measured_once_and_the_run_ends(table5):
    sc = config.override(table5, "landing.lock", False)
    res, task = landing.run_landing(sc, [1])
    rep = task.report(0, res.status[0], res.reason[0])
    assert rep["success"], rep["reason"]
    assert "locked" not in [p["phase"] for p in rep["phases"]]
    assert 0.0 <= rep["creep_before_lock"] < sc.landing.settle_speed
    # the lock's moment: lock_delay after grounded; the run ends post_landing_time later
    end = float(res.recording.t[res.end_step[0]])
    assert end == pytest.approx(rep["lock_time"] + sc.landing.post_landing_time, abs=0.02)


class ParkedOnRollingDeck(Parked):
    """Parked, and set level with the rolling deck; locked at lock_at; records the vehicle's
    position in the deck's own frame (MuJoCo's poses) and the deck's roll and pitch."""

    def __init__(self, sc, seeds, lock_at):
        super().__init__(sc, seeds, lock_at)
        self.rel, self.angles, self.heights = [], [], []

    def allocate(self, sim, nrec):
        super().allocate(sim, nrec)
        st = self.deck.state()
        a = sim.plant.qpos_adr
        sim.qpos[:, a + 3:a + 7] = [deck_quat(st.rows[i]) for i in range(self.n)]
        sim.forward()

    def after_step(self, t, sim, ends):
        super().after_step(t, sim, ends)
        d = sim.poses(0)   # MuJoCo's poses of simulation 0 (mj_kinematics)
        p = sim.plant
        self.rel.append(d.xmat[p.deck].reshape(3, 3).T @ (d.xpos[p.body] - d.xpos[p.deck]))
        st = self.deck.truth
        self.angles.append((st.rows["roll"][0, 0], st.rows["pitch"][0, 0]))
        # MuJoCo's spot height (the deck body's origin) and the centre of motion's (the ship)
        self.heights.append((d.xpos[p.deck][2], st.rows["centre"][0, 2]))


def deck_quat(row):
    """The deck's attitude (w, x, y, z) from its yaw, pitch and roll (a DECK_STATE row)."""
    q = np.zeros(4)
    mat = np.zeros(9)
    cy, sy = math.cos(row["yaw"]), math.sin(row["yaw"])
    cp, sp = math.cos(row["pitch"][0]), math.sin(row["pitch"][0])
    cr, sr = math.cos(row["roll"][0]), math.sin(row["roll"][0])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    mat[:] = (rz @ ry @ rx).ravel()
    mujoco.mju_mat2Quat(q, mat)
    return q


@pytest.mark.slow
@pytest.mark.parametrize("spot", [None, (-20.0, 3.0, 8.0)], ids=["frigate", "own_spot"])
def test_a_locked_vehicle_stays_on_its_spot_on_a_deck_rolling_in_sea_state_6(table5, spot):
    # the frigate's helideck (45 m aft, 5 m up) and a spot of one's own (ship.spot): 20 m
    # aft, 3 m to port, 8 m up, where roll also moves it up and down
    sc = config.override(table5, "ship.sea", {"sea_state": 6, "wave_direction_deg": 255.0})
    if spot is not None:
        sc = config.override(sc, "ship.spot", list(spot))
    sc = sc.replace(simulation=config.Simulation(duration=61.0),
                    wind=config.Wind(enabled=False))
    assert sc.rolls
    sim = loop.BatchSim(sc, [0])
    assert sim.plant.deck_joints == 6
    task = ParkedOnRollingDeck(sc, [0], lock_at=1.0)
    res = sim.run(task)
    assert res.status[0] == loop.ExitStatus.COMPLETED, res.reason[0]
    rel = np.array(task.rel)
    locked = rel[100:]                         # from the lock (t = 1 s) on
    drift = np.linalg.norm(locked - locked[0], axis=1).max()
    assert drift < 0.01, drift
    roll, pitch = np.array(task.angles).T
    assert np.degrees(roll.std()) > 0.5 and np.degrees(pitch.std()) > 0.3   # it really moves
    # the spot's height in MuJoCo = the centre's + the lever turned by the deck's angles (the
    # turn's heel, 9.7 deg here, makes the second-order terms 8 cm: the exact rotation is used)
    from mjlander.core.geometry import rotate_zyx1

    lz = sc.ship.spot[2]
    spot_z, centre_z = np.array(task.heights).T
    lever = np.array(sc.ship.spot)
    exact = centre_z + np.array([rotate_zyx1(0.0, p, r, lever)[2] for r, p in zip(roll, pitch)])
    # (one step apart: after_step reads MuJoCo's pose of the step just taken and the deck's
    # truth of the period the step began, so each pose matches the next record's truth)
    assert np.abs(spot_z[:-1] - exact[1:]).max() < 1e-4
    assert np.abs(spot_z - (centre_z + lz)).max() > 0.5    # without the pitch term: far off


@pytest.mark.slow
def test_the_sea_state_scenarios_run_and_report(scenario_dir):
    for ss in (4, 5, 6):
        sc = config.load_scenario(scenario_dir / f"ship_landing_ss{ss}.yaml")
        assert sc.rolls and sc.sea.significant_height == config.SEA_STATES[ss][0]
    sc = config.load_scenario(scenario_dir / "ship_landing_ss6.yaml")
    res, task = landing.run_landing(sc, [1])
    rep = task.report(0, res.status[0], res.reason[0])
    assert rep["first_contact_time"] is not None and rep["position_error"] < 0.5
    assert "relative_vertical_speed" in rep and rep["reason"]


@pytest.mark.slow
def test_the_multirate_step_in_flight_lands_as_the_reference(near_start):
    """simulation.flight_timestep: far above the deck one physics step per control period
    (the default) instead of ten; near it, and from first contact, the 1 ms step. Against the
    reference (flight_timestep = timestep): the same outcome, touchdown figures within the
    issue's tolerances (5 mm, 0.02 m/s), the legs extended in flight."""
    sc = near_start
    assert sc.simulation.flight_substeps == 1
    ref = config.override(sc, "simulation.flight_timestep", sc.simulation.timestep)
    assert ref.simulation.flight_substeps == 0
    reps = {}
    for name, s in (("multirate", sc), ("reference", ref)):
        res, task = landing.run_landing(s, [0, 5])
        reps[name] = [task.report(i, res.status[i], res.reason[i]) for i in range(2)]
        if name == "multirate":
            steps = int((res.end_step + 1).sum())
            assert 0.5 * steps < task.culled < steps      # most of the flight at 10 ms
            legs = task.physics.plant.leg_qpos_adr
            assert np.abs(res.recording.qpos[: int(20.0 / 0.01), :, legs]).max() < 1e-3
    for a, b in zip(reps["multirate"], reps["reference"]):
        assert a["status"] == b["status"] == "landed" and a["success"] and b["success"]
        assert abs(a["position_error"] - b["position_error"]) < 0.005
        assert abs(a["relative_vertical_speed"] - b["relative_vertical_speed"]) < 0.02
        assert abs(a["first_contact_time"] - b["first_contact_time"]) < 0.05
        assert a["position_error"] != b["position_error"]   # it did step differently


@pytest.mark.slow
def test_the_locked_step_changes_nothing_before_the_lock(near_start):
    """simulation.locked_timestep: once the deck lock has welded the vehicle to the deck, the
    2 ms step (the default) instead of the 1 ms reference. Everything before the lock is the
    same bit for bit (touchdown figures included); after it the vehicle's place on the deck
    stays within 1 mm of the reference's."""
    sc = near_start
    assert sc.simulation.locked_substeps == 5
    ref = config.override(sc, "simulation.locked_timestep", sc.simulation.timestep)
    assert ref.simulation.locked_substeps == 0
    runs = {}
    for name, s in (("locked step", sc), ("reference", ref)):
        res, task = landing.run_landing(s, [0])
        runs[name] = (res, task, task.report(0, res.status[0], res.reason[0]))
    (res, task, rep), (res_ref, task_ref, rep_ref) = runs["locked step"], runs["reference"]
    assert rep["status"] == rep_ref["status"] == "landed"
    lock = int(round(task.locked_at[0] / sc.simulation.control_period))
    assert lock == int(round(task_ref.locked_at[0] / sc.simulation.control_period))
    assert res.end_step[0] == res_ref.end_step[0] > lock + 100     # 3 s simulated after the lock
    q, q_ref = res.recording.qpos[:, 0], res_ref.recording.qpos[:, 0]
    assert np.array_equal(q[: lock + 1], q_ref[: lock + 1])
    assert not np.array_equal(q[lock + 1:], q_ref[lock + 1:])      # it did step differently
    for key in ("first_contact_time", "position_error", "relative_vertical_speed",
                "peak_normal_force", "peak_leg_force", "creep_before_lock"):
        assert rep[key] == rep_ref[key], key
    pa = task.physics.plant
    rel = q[lock:, pa.qpos_adr:pa.qpos_adr + 3] - q[lock:, pa.deck_qpos_adr:pa.deck_qpos_adr + 3]
    rel_ref = (q_ref[lock:, pa.qpos_adr:pa.qpos_adr + 3]
               - q_ref[lock:, pa.deck_qpos_adr:pa.deck_qpos_adr + 3])
    assert np.abs(rel - rel_ref).max() < 1e-3


def test_the_fine_height_bounds_where_the_loop_steps_one_physics_step_at_a_time():
    """step_plan: a simulation in flight whose feet are below simulation.fine_height above the
    deck (or that has touched it) is stepped finely; above, coarsely; once landed, coarsely and
    watched. The feet are the vehicle's origin less the clearance."""
    from mjlander.core.contract import STEP_PLAN
    from mjlander.tasks.landing.contact import NEAR_DECK_PARAMS, step_plan
    from mjlander.tasks.landing.phases import HOLD, LANDED
    from mjlander.world.ship.ship import DECK_STATE

    n, clearance, fine = 5, 0.6, 3.0
    deck = np.zeros(n, DECK_STATE)
    deck["pos"][:, 2] = 1.5
    feet = np.array([fine + 0.01, fine - 0.01, 0.5, 10.0, 0.2])   # feet above the deck, m
    qpos, qvel = np.zeros((n, 7)), np.zeros((n, 6))
    qpos[:, 2] = deck["pos"][:, 2] + clearance + feet
    phase = np.array([HOLD, HOLD, HOLD, HOLD, LANDED], dtype=np.int64)
    active = np.ones(n, dtype=bool)
    first_contact = np.full(n, np.nan)
    first_contact[3] = 40.0     # touched once, bounced up: fine until landed
    near = np.zeros(1, NEAR_DECK_PARAMS)
    near["z_adr"], near["vz_adr"], near["clearance"] = 2, 2, clearance
    near["reach"], near["dt"], near["fine_height"] = 1.2, 0.01, fine
    plan = np.zeros(n, STEP_PLAN)
    counts = step_plan(qpos, qvel, deck, active, phase, first_contact, near, plan)
    assert plan["fine"].tolist() == [False, True, True, True, False]
    assert plan["coarse"].tolist() == [True, False, False, False, True]
    assert plan["watch"].tolist() == [False, False, False, False, True]
    assert counts[:3] == (2, 3, 1)
    near["fine_height"] = 1.0
    step_plan(qpos, qvel, deck, active, phase, first_contact, near, plan)
    assert plan["fine"].tolist() == [False, False, True, True, False]


@pytest.mark.slow
def test_the_fine_height_changes_nothing_at_the_reference_physics(near_start):
    """At the reference physics (every step at simulation.timestep) fine and coarse stepping
    take the same steps: the landing is the same bit for bit whatever the fine height, so the
    paper's path does not depend on it. As configured (10 ms in flight) it does."""
    ref = config.override(near_start, "simulation.flight_timestep", 0.001)
    ref = config.override(ref, "simulation.locked_timestep", 0.001)
    out = {}
    for name, sc in (("reference", ref), ("configured", near_start)):
        for h in (1.0, 3.0):
            res, task = landing.run_landing(config.override(sc, "simulation.fine_height", h), [0])
            out[name, h] = (res.recording.qpos[:, 0], task.report(0, res.status[0],
                                                                  res.reason[0]))
    (q1, r1), (q3, r3) = out["reference", 1.0], out["reference", 3.0]
    assert np.array_equal(q1, q3) and r1["position_error"] == r3["position_error"]
    assert r1["status"] == "landed"
    assert not np.array_equal(out["configured", 1.0][0], out["configured", 3.0][0])
