"""What a run records: time-major arrays at the control rate, a batch's result, and the
reader of a run's timeseries.npz (load_series: what `mjlander run` and `land` write, checked
before a replay or a video uses it)."""

from __future__ import annotations

import dataclasses
import functools
import math
import mmap
from pathlib import Path

import numpy as np

from mjlander.config import ConfigError, Scenario
from mjlander.core.jit import entry, kernel

# records at least this large are mapped rather than allocated (zeros)
_MAPPED = 1 << 16   # bytes


def zeros(shape, dtype=np.float64) -> np.ndarray:
    """np.zeros(shape, dtype) for a record: a large one on anonymous memory of its own, whose
    pages the OS maps zeroed when first written. A run's records are sized for its whole
    duration (600 s of a landing: 60,001 rows) and mostly left unwritten by an episode that ends
    early; np.zeros zeroed them in full (its heap reuses freed blocks), about a quarter of a
    vector environment's episode start (issue 31)."""
    dtype = np.dtype(dtype)
    nbytes = math.prod(shape) * dtype.itemsize
    if nbytes < _MAPPED:
        return np.zeros(shape, dtype)
    return np.frombuffer(mmap.mmap(-1, nbytes), dtype).reshape(shape)


@dataclasses.dataclass
class Recording:
    """Time-major records at the control rate, index k at t = k * control_period.

    State arrays hold the state at t_k; command arrays hold what was applied over [t_k, t_k+1).
    Rows past a simulation's end repeat its last state.
    """

    t: np.ndarray            # s, (n,)
    pos: np.ndarray          # m, (n, nsim, 3)
    quat: np.ndarray         # (n, nsim, 4)
    vel: np.ndarray          # m/s, world, (n, nsim, 3)
    angvel: np.ndarray       # rad/s, body, (n, nsim, 3)
    pos_meas: np.ndarray     # filtered, m, (n, nsim, 3)
    euler_meas: np.ndarray   # filtered, rad, (n, nsim, 3)
    pos_ref: np.ndarray      # m, (n, nsim, 3)
    psi_ref: np.ndarray      # rad, (n, nsim)
    u: np.ndarray            # (u_z, u_theta, u_phi, u_psi), (n, nsim, 4)
    motor: np.ndarray        # rad/s, (n, nsim, rotors)
    rudder: np.ndarray       # rad, (n, nsim)
    wind: np.ndarray         # air velocity, m/s, (n, nsim, 3)
    wind_force: np.ndarray   # N, (n, nsim, 3)
    qpos: np.ndarray         # full MuJoCo qpos, for replay, (n, nsim, nq)
    qvel: np.ndarray         # full MuJoCo qvel, (n, nsim, nv)
    extra: dict = dataclasses.field(default_factory=dict)
    lean: bool = False       # only t, pos and pos_ref (and the task's lean extras) recorded

    # what a lean recording keeps: enough for the tracking and final-10 % errors of a sweep or
    # Monte Carlo run (the touchdown figures come from the task's monitor, not the recording)
    LEAN = ("t", "pos", "pos_ref")

    @classmethod
    def _shapes(cls, n: int, nsim: int, nq: int, nv: int, lean: bool, rotors: int = 4) -> dict:
        shapes = dict(t=(n,), pos=(n, nsim, 3), quat=(n, nsim, 4), vel=(n, nsim, 3),
                      angvel=(n, nsim, 3), pos_meas=(n, nsim, 3), euler_meas=(n, nsim, 3),
                      pos_ref=(n, nsim, 3), psi_ref=(n, nsim), u=(n, nsim, 4),
                      motor=(n, nsim, rotors), rudder=(n, nsim), wind=(n, nsim, 3),
                      wind_force=(n, nsim, 3), qpos=(n, nsim, nq), qvel=(n, nsim, nv))
        return {k: (0,) + s[1:] if lean and k not in cls.LEAN else s for k, s in shapes.items()}

    @classmethod
    def nbytes(cls, n: int, nsim: int, nq: int, nv: int, *, lean: bool = False,
               rotors: int = 4) -> int:
        """Bytes that allocate() takes (the task's records come on top, less than this)."""
        return 8 * sum(math.prod(s) for s in cls._shapes(n, nsim, nq, nv, lean,
                                                         rotors).values())

    @classmethod
    def allocate(cls, n: int, nsim: int, nq: int, nv: int, *, lean: bool = False,
                 rotors: int = 4) -> Recording:
        """Zeroed records for n control steps (rotors: the motors'); lean: the fields not in
        LEAN get no rows."""
        return cls(**{k: zeros(s) for k, s in cls._shapes(n, nsim, nq, nv, lean,
                                                             rotors).items()}, lean=lean)

    def write(self, k: int, pairs, active: np.ndarray | None) -> None:
        """Row k of each (record, value) pair; active (nsim,): only those simulations, the
        others repeat their last row (None: all)."""
        for arr, value in pairs:
            if active is None:
                arr[k] = value
            else:
                arr[k] = np.where(active.reshape((-1,) + (1,) * (value.ndim - 1)), value,
                                  arr[k - 1])

    def write_step(self, k: int, active: np.ndarray | None, qpos, qvel, pos_meas, euler_meas,
                   pos_ref, psi_ref, u, motor, rudder, wind, wind_force, *,
                   same_types: bool = False) -> None:
        """Row k of every record of a full (not lean) recording, as write() with these
        (record, value) pairs, in one compiled call (values of another shape than a record's
        row, which numpy broadcasts: write() itself). same_types: the values are the arrays, or
        have the types, of the last such call (its compiled version is called directly:
        core.jit.entry)."""
        args = (k, active is not None, self._all if active is None else active,
                self.qpos, qpos, self.qvel, qvel, self.pos_meas, pos_meas, self.euler_meas,
                euler_meas, self.pos_ref, pos_ref, self.u, u, self.motor, motor, self.wind,
                wind, self.wind_force, wind_force, self.psi_ref, psi_ref, self.rudder, rudder)
        fast = self.__dict__.get("_entry")
        if same_types and fast is not None:
            fast(*args)
            return
        self.__dict__["_entry"] = None
        pairs = tuple(zip(args[3::2], args[4::2]))
        if any(np.shape(v) != r.shape[1:] or not isinstance(v, np.ndarray)
               or v.dtype != r.dtype for r, v in pairs):
            self.write(k, pairs, active)
            return
        _write_step(*args)
        if same_types:
            self.__dict__["_entry"] = entry(_write_step)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state.pop("_entry", None)   # a compiled function: made again after a first call
        return state

    @functools.cached_property
    def _all(self) -> np.ndarray:
        return np.ones(self.qpos.shape[1], bool)

    def vehicle_from_state(self, pos: slice, quat: slice, vel: slice, angvel: slice) -> None:
        """pos, quat, vel, angvel from the recorded qpos and qvel (their slices there)."""
        self.pos[:] = self.qpos[:, :, pos]
        self.quat[:] = self.qpos[:, :, quat]
        self.vel[:] = self.qvel[:, :, vel]
        self.angvel[:] = self.qvel[:, :, angvel]

    def arrays(self) -> dict[str, np.ndarray]:
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if f.name not in ("extra", "lean")}
        out.update(self.extra)
        return out

    def select(self, i: int, end: int) -> dict[str, np.ndarray]:
        """Simulation i's records up to step end (inclusive), its axis dropped."""
        out = {}
        for k, v in self.arrays().items():
            out[k] = v[: end + 1] if v.ndim == 1 else v[: end + 1, i]
        return out


@kernel
def _row2(k, masked, active, rec, value):
    """Row k of rec (n, nsim, d) from value (nsim, d): where masked, only the active
    simulations; the others repeat row k - 1 (Recording.write)."""
    for i in range(value.shape[0]):
        keep = masked and not active[i]
        for j in range(value.shape[1]):
            rec[k, i, j] = rec[k - 1, i, j] if keep else value[i, j]


@kernel
def _row1(k, masked, active, rec, value):
    """_row2 for a record of one number per simulation, rec (n, nsim), value (nsim,)."""
    for i in range(value.shape[0]):
        rec[k, i] = rec[k - 1, i] if masked and not active[i] else value[i]


@kernel
def _write_step(k, masked, active, r0, v0, r1, v1, r2, v2, r3, v3, r4, v4, r5, v5, r6, v6, r7, v7,
                r8, v8, r9, v9, r10, v10):
    """Recording.write_step's rows: nine (nsim, d) records and values, then two (nsim,)."""
    _row2(k, masked, active, r0, v0)
    _row2(k, masked, active, r1, v1)
    _row2(k, masked, active, r2, v2)
    _row2(k, masked, active, r3, v3)
    _row2(k, masked, active, r4, v4)
    _row2(k, masked, active, r5, v5)
    _row2(k, masked, active, r6, v6)
    _row2(k, masked, active, r7, v7)
    _row2(k, masked, active, r8, v8)
    _row1(k, masked, active, r9, v9)
    _row1(k, masked, active, r10, v10)


@dataclasses.dataclass
class BatchResult:
    scenario: Scenario
    seeds: np.ndarray
    status: np.ndarray       # ExitStatus per simulation, (nsim,)
    reason: np.ndarray       # text per simulation, (nsim,)
    end_step: np.ndarray     # last recorded step per simulation, (nsim,)
    recording: Recording
    wall_time: float
    task: object = None
    variation: object = None   # the per-simulation values (mjlander.sim.variation.Variation)


# what a video needs of a recording, (rows, ...) each; a landing's also LANDING_SERIES
# what a recording file must hold (timeseries.npz; Recording.select's keys), a landing's besides
SERIES = ("t", "qpos", "pos", "vel", "pos_ref", "wind")


LANDING_SERIES = ("deck_pos", "deck_vel", "deck_yaw", "phase")


def load_series(path: Path, nq: int, landing: bool) -> dict:
    """A run's timeseries.npz, checked to be one that `run` or `land` wrote for this model."""
    import zipfile

    try:
        with np.load(path, allow_pickle=False) as z:
            series = {k: z[k] for k in z.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
        raise ConfigError(f"{path}: not a readable .npz recording ({e})") from None
    need = SERIES + (LANDING_SERIES if landing else ())
    missing = [k for k in need if k not in series]
    if missing:
        raise ConfigError(f"{path}: not a mjlander recording (no {', '.join(missing)})")
    t = series["t"]
    if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ConfigError(f"{path}: t [s] must be increasing finite times, at least 2")
    for k in need[1:]:
        if len(series[k]) != len(t) or not np.all(np.isfinite(series[k])):
            raise ConfigError(f"{path}: {k} must have finite values, one row per time "
                              f"({len(t)}), got shape {series[k].shape}")
    if series["qpos"].shape != (len(t), nq):
        raise ConfigError(f"{path}: qpos has shape {series['qpos'].shape}; the run's model "
                          f"(its config.yaml) needs ({len(t)}, {nq})")
    return series
