"""The loop's calls that skip numba's dispatch (mjlander.core.jit.entry) do so only while their
arguments are what they were: a task that swaps its Setpoint's arrays, or returns a yaw of
another shape, is flown and recorded as through numba's dispatch (and as numpy's assignment
broadcasts), and a full recording still pickles."""

import pickle

import numpy as np

from mjlander import config
from mjlander.core.contract import Setpoint, Task
from mjlander.sim import loop


class Swapping(Task):
    """Hover setpoints whose arrays change under the same Setpoint object: after step 3 its
    pos becomes a strided view, its psi a scalar (numpy broadcasts it), its acc an array."""

    def __init__(self, n):
        self.sp = Setpoint(np.zeros((n, 3)), None, None, np.zeros(n))
        self.big = np.zeros((n, 6))
        self.given = []

    def setpoint(self, t, obs, ends):
        k = int(round(t / 0.01))
        target = np.array([0.01 * k, -0.02 * k, 0.03 * k])
        if k <= 3:
            self.sp.pos[:] = target
        else:
            self.big[:, ::2] = target
            self.sp.pos = self.big[:, ::2]   # layout A, not C
            self.sp.psi = 0.1 * k            # a scalar
            self.sp.acc = np.zeros((len(self.big), 3))
        self.given.append(np.array(self.sp.pos))
        return self.sp


def test_swapped_setpoint_arrays_are_flown_and_recorded_as_given():
    sc = config.override(config.load_scenario("hover"), "simulation.duration", 0.1)
    task = Swapping(2)
    res = loop.BatchSim(sc, [0, 1]).run(task)
    rec = res.recording
    steps = int(res.end_step.max()) + 1
    np.testing.assert_array_equal(rec.pos_ref[:steps], np.array(task.given[:steps]))
    np.testing.assert_array_equal(rec.psi_ref[4:steps], np.full((steps - 4, 2), 0.1)
                                  * np.arange(4, steps)[:, None])
    # the same setpoints in a new Setpoint every step: every call through numba's dispatch
    fresh = Fresh(task.given)
    ref = loop.BatchSim(sc, [0, 1]).run(fresh)
    np.testing.assert_array_equal(ref.recording.pos_ref, rec.pos_ref)
    np.testing.assert_array_equal(ref.recording.psi_ref, rec.psi_ref)
    np.testing.assert_array_equal(ref.recording.u, rec.u)
    pickle.loads(pickle.dumps(rec))   # the cached entry point is not part of the record


class Fresh(Task):
    """Swapping's setpoints, each step a new Setpoint of new C arrays."""

    def __init__(self, given):
        self.given = given

    def setpoint(self, t, obs, ends):
        k = int(round(t / 0.01))
        n = len(self.given[k])
        psi = np.zeros(n) if k <= 3 else np.full(n, 0.1 * k)
        return Setpoint(np.array(self.given[k]), None, None if k <= 3 else np.zeros((n, 3)), psi)
