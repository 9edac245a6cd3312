"""Failures beyond a rotor's lost thrust (mjlander.vehicle.faults, issue 30 item 5): an ESC
dropout (the rotor dead for a while, then back), a stuck rudder (the paper's frame) and a fault
timed from a landing phase: what the allocation gives through each, the landings' outcomes and
their reports, and the faults a scenario cannot have as one line."""

import json

import numpy as np
import pytest

from mjlander import config
from mjlander.app.cli import main
from mjlander.config import ConfigError
from mjlander.vehicle.actuation import Allocator
from mjlander.vehicle.faults import RotorFault


def _fault(scenario, **kw):
    return config.override(config.load_scenario(scenario), "faults", kw)


def test_a_dropout_cuts_the_rotor_for_its_duration_and_gives_it_back():
    sc = _fault("ship_landing_hexa", kind="dropout", rotor=3, time=10.0, duration=0.5,
                detected=False)
    a = Allocator(sc.vehicle)
    f = RotorFault(sc, [0, 1], a)
    u = np.array([[981.0, 5.0, -3.0, 1.0]] * 2)
    for t, dead in ((9.99, False), (10.0, True), (10.49, True), (10.5, False), (20.0, False)):
        alloc = a.allocate(u)
        before = alloc.motor.copy()
        f.apply(t, u, alloc)
        if dead:
            assert np.all(alloc.motor[:, 2] == 0.0), t
            np.testing.assert_array_equal(np.delete(alloc.motor, 2, 1),
                                          np.delete(before, 2, 1))
        else:
            np.testing.assert_array_equal(alloc.motor, before)
    # detected, the rotors left give the demand during the dropout (the PPNNPN hexa)
    sc = config.override(config.override(sc, "vehicle.frame.layout", "hexa_ppnnpn"),
                         "faults.detected", True)
    a = Allocator(sc.vehicle)
    f = RotorFault(sc, [0], a)
    alloc = a.allocate(u[:1])
    f.apply(10.2, u[:1], alloc)
    assert alloc.motor[0, 2] == 0.0
    np.testing.assert_allclose(a.B @ alloc.motor[0], u[0] * [1, 1, 1, a.k_r], atol=1e-6)


def test_a_stuck_rudder_holds_the_deflection_it_had():
    sc = _fault("ship_landing", kind="rudder", rotor=2, time=5.0, detected=False)
    a = Allocator(sc.vehicle)
    f = RotorFault(sc, [0], a)
    first = a.allocate(np.array([[981.0, 0.0, 0.0, 2.0]]))
    f.apply(5.0, None, first)
    held = first.rudder[0, 1]
    assert held != 0.0
    later = a.allocate(np.array([[981.0, 0.0, 0.0, -3.0]]))
    free = later.rudder[0].copy()
    f.apply(30.0, None, later)
    assert later.rudder[0, 1] == held and free[1] != held
    np.testing.assert_array_equal(np.delete(later.rudder[0], 1), np.delete(free, 1))


@pytest.mark.parametrize("scenario, kw, says", [
    ("ship_landing_hexa", dict(kind="rudder", detected=False), "faults.kind: a stuck rudder"),
    ("ship_landing", dict(kind="rudder"), "faults.detected: a stuck rudder is not re-planned"),
    ("ship_landing", dict(kind="rudder", rotor=5, detected=False),
     "faults.rotor: the frame has 4 rudders"),
])
def test_a_fault_the_frame_cannot_have_is_refused(scenario, kw, says):
    sc = _fault(scenario, **kw)
    with pytest.raises(ConfigError, match=says):
        RotorFault(sc, [0], Allocator(sc.vehicle))


def test_a_phase_fault_on_a_path_is_one_line(tmp_path, capsys):
    assert main(["run", "hover", "--set", "vehicle.frame.layout=hexa_ppnnpn", "--set",
                 "vehicle.arm_length=1.0", "--set", "faults={phase: descend}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "faults.phase: this scenario's task has no phase" in err[0]


def _land(tmp_path, scenario, *sets):
    argv = ["land", scenario, "--seed", "0", "--out", str(tmp_path / "o"), "--force"]
    for s in sets:
        argv += ["--set", s]
    main(argv)
    rep = json.loads((tmp_path / "o" / "touchdown.json").read_text())
    return rep, np.load(tmp_path / "o" / "timeseries.npz")


def test_faults_in_landings_end_as_their_reports_say(tmp_path):
    # a rotor lost one second into the descent: the fault's time is the descent's entry + 1 s
    rep, ts = _land(tmp_path, "ship_landing_hexa_fault", "faults.phase=descend",
                    "faults.time=1.0")
    descend = next(p["t"] for p in rep["phases"] if p["phase"] == "descend")
    assert rep["fault"]["phase"] == "descend"
    assert rep["fault"]["time"] == pytest.approx(descend + 1.0, abs=1e-9)
    assert rep["success"], rep["reason"]
    # and the rotor did stop then: turning 10 ms before, at 0 rad/s from the fault on
    motor = ts["motor"][:, 0] if ts["motor"].ndim == 3 else ts["motor"]
    before, at = np.searchsorted(ts["t"], [descend + 0.99 - 1e-9, descend + 1.0 - 1e-9])
    assert motor[before, 0] > 0 and np.all(motor[at:at + 200, 0] == 0)
    # a 2 s ESC dropout on the fault-tolerant hexa: re-planned it lands, unplanned it tumbles
    rep, ts = _land(tmp_path, "ship_landing_hexa_fault", "faults.kind=dropout",
                    "faults.duration=2.0")
    assert rep["success"] and rep["fault"]["duration"] == 2.0
    k = np.searchsorted(ts["t"], [89.99, 90.0, 91.99, 92.0])
    motor = ts["motor"][:, 0] if ts["motor"].ndim == 3 else ts["motor"]
    assert motor[k[0], 0] > 0 and motor[k[1], 0] == 0 and motor[k[2], 0] == 0
    assert motor[k[3], 0] > 0
    rep, _ = _land(tmp_path, "ship_landing_hexa_fault", "faults.kind=dropout",
                   "faults.duration=2.0", "faults.detected=false")
    assert not rep["success"] and rep["reason"] == "tilt above 90 deg"
    # a stuck rudder on the paper's quadrotor, from the start of the descent: it lands, the
    # rudder's recorded deflection flat from then on
    rep, ts = _land(tmp_path, "ship_landing", "faults={kind: rudder, rotor: 1, phase: descend, "
                    "time: 0, detected: false}")
    assert rep["success"] and rep["fault"]["kind"] == "rudder"
    t0 = rep["fault"]["time"]
    k0 = np.searchsorted(ts["t"], t0 - 1e-9)
    end = np.searchsorted(ts["t"], rep["first_contact_time"])
    rudder = ts["rudder"].ravel()
    assert np.ptp(rudder[k0:end]) == 0.0 and np.ptp(rudder[:k0]) > 0.0
