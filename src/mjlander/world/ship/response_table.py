"""A ship's response brought as RAOs (ship.response: an imported table), and the importers that
make one from the tools ships are analysed with: a Capytaine dataset (NetCDF, at rest or with
forward speed), WAMIT output (.1, .3, .hst with the mass matrix; or its .4 RAOs), a WEC-Sim
BEMIO .h5 and an RAO CSV with its conventions written down (mjlander ship import;
docs/own_ship.md).

The table is ours: the six motions' complex transfer functions about a reference point (the
point the deck's ship.spot is measured from), m/m and rad/m, in Capytaine's e^(-i omega_e t)
time convention (the motion is Re(H a e^(-i omega_e t)) for a wave a cos(omega t) at the
reference point), axes x forward, y to port, z up (roll port side up, pitch bow down, yaw bow to
port), over wave frequency omega rad/s, heading beta over [0, pi] (the waves' direction of
travel relative to the bow: 0 following, pi / 2 travelling to port, pi head seas; evenly
spaced) and ship speed m/s, with the particulars the heel in turns needs (KG, draught, GM) and
the roll's natural period and damping. Unlike the frigate's hydrodynamic database (rao.
ShipResponse) an imported table is final: its roll damping is what the data had (BEM data get
the viscous roll damping the import is told), it is not relinearised in each sea, and fins
cannot be added to it.

Each importer states its conversion to this convention on the function that makes it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from mjlander.config import ConfigError
from mjlander.world.ship.hydrodynamics import DOFS, ROLL
from mjlander.world.ship.rao import ShipResponse

KIND = "mjlander response table"
NEEDED = ("kg", "draught", "gm", "mass", "roll_natural_period", "roll_damping")


def _fail(path, what: str):
    raise ConfigError(f"{path}: {what}")


class ResponseTable(ShipResponse):
    """An imported response (the module's docstring has the table's conventions), with the
    interface of rao.ShipResponse: omega, heading, speed, transfer, info, at_speed, __call__,
    natural_roll_period, roll_oscillator.

    Args:
      omega: rad/s (nw,) increasing. heading: rad (nh,) evenly over [0, pi]. speed: m/s (ns,)
        increasing from 0. transfer: (ns, nw, nh, 6) complex. info: the particulars (NEEDED
        keys: kg, draught m, gm m, mass kg, roll_natural_period s, roll_damping fraction of
        critical; and any others, e.g. length, reference_point). where: what to name in errors.
    """

    def __init__(self, omega, heading, speed, transfer, info: dict, where="response table"):
        omega, heading, speed = (np.asarray(a, float) for a in (omega, heading, speed))
        transfer = np.asarray(transfer, complex)
        for name, a in (("omega", omega), ("heading", heading), ("speed", speed)):
            if a.ndim != 1 or len(a) < 1 or not np.all(np.isfinite(a)):
                _fail(where, f"{name}: must be one or more finite values")
            if np.any(np.diff(a) <= 0):
                _fail(where, f"{name}: must increase (got {a[:6].round(4).tolist()}...)")
        if omega[0] <= 0:
            _fail(where, f"omega [rad/s]: must be > 0, got {omega[0]:g}")
        if abs(heading[0]) > 1e-6 or abs(heading[-1] - math.pi) > 1e-6 or len(heading) < 3:
            _fail(where, f"heading: must cover 0 to 180 deg in 3 or more steps (the waves' "
                         f"direction of travel off the bow), got "
                         f"{np.degrees(heading).round(2).tolist()} deg")
        if np.ptp(np.diff(heading)) > 1e-6:
            _fail(where, f"heading: must be evenly spaced, got "
                         f"{np.degrees(heading).round(2).tolist()} deg")
        if abs(speed[0]) > 1e-9:
            _fail(where, f"speed [m/s]: must start at 0, got {speed[0]:g}")
        if transfer.shape != (len(speed), len(omega), len(heading), 6):
            _fail(where, f"the transfer functions have shape {transfer.shape}, not (speeds, "
                         f"frequencies, headings, 6 dofs) = "
                         f"{(len(speed), len(omega), len(heading), 6)}")
        if not np.all(np.isfinite(transfer)):
            _fail(where, "the transfer functions are not finite everywhere")
        missing = [k for k in NEEDED if k not in info]
        if missing:
            _fail(where, f"no {missing[0]} among the particulars (needs {', '.join(NEEDED)})")
        bad = [k for k in NEEDED if not (isinstance(info[k], (int, float)) and
                                         math.isfinite(info[k]) and info[k] >= 0)]
        if bad:
            _fail(where, f"{bad[0]}: must be a finite number >= 0, got {info[bad[0]]!r} (give "
                         "it: the data did not hold it)")
        self.omega, self.heading, self.speed = omega, heading, speed
        self.transfer = {d: transfer[..., k] for k, d in enumerate(DOFS)}
        self.info = dict(info)
        self.stabilisers = None
        self.roll_amplitude = None
        self.info.setdefault("length", float("nan"))

    def natural_roll_period(self) -> float:
        return float(self.info["roll_natural_period"])

    def roll_oscillator(self, speed):
        """The roll as a damped oscillator for the heel in turns: the table's natural frequency
        and damping at every speed, the hull's stiffness carrying all the heeling moment."""
        u = np.asarray(speed, float)
        wn = 2 * math.pi / self.natural_roll_period()
        return (np.full(u.shape, wn), np.full(u.shape, float(self.info["roll_damping"])),
                np.ones(u.shape))

    def save(self, path: str | Path) -> None:
        """Write the table as an npz (``ship.response: PATH`` reads it)."""
        t = np.stack([self.transfer[d] for d in DOFS], axis=-1)
        np.savez_compressed(path, kind=KIND, omega=self.omega, heading=self.heading,
                            speed=self.speed, transfer_re=t.real, transfer_im=t.imag,
                            info=json.dumps(self.info))

    @classmethod
    def load(cls, path: str | Path) -> ResponseTable:
        """Read a table written by save (a ConfigError naming the file and the key otherwise)."""
        try:
            z = np.load(path, allow_pickle=False)
            keys = set(z.files)
            need = {"omega", "heading", "speed", "transfer_re", "transfer_im", "info"}
            if need - keys:
                _fail(path, f"no {sorted(need - keys)[0]!r} in the response table")
            info = json.loads(str(z["info"]))
            return cls(z["omega"], z["heading"], z["speed"], z["transfer_re"] +
                       1j * z["transfer_im"], info, where=path)
        except (OSError, ValueError) as e:
            _fail(path, f"not a response table ({str(e).splitlines()[0]})")


def is_table(path) -> bool:
    """Whether the npz at path is a response table (else a hydrodynamic database)."""
    try:
        with np.load(path, allow_pickle=False) as z:
            return "kind" in z.files and str(z["kind"]) == KIND
    except (OSError, ValueError):
        return False


# --- solving the equation of motion from BEM coefficients -----------------------------------

def _motions(omega_e, mass, added, damping, stiffness, force, roll_damping):
    """xi = [-omega_e^2 (M + A) - i omega_e (B + B_v) + C]^-1 F per point (Capytaine's
    e^(-i omega t)), with B_v the viscous roll damping roll_damping x critical at the natural
    roll frequency (critical 2 sqrt(C44 (I44 + A44))). Shapes: omega_e (...), mass and
    stiffness (6, 6), added and damping (..., 6, 6), force (..., 6)."""
    wn = _natural_roll(omega_e, mass, added, stiffness)
    a44 = _at(omega_e, added[..., ROLL, ROLL], wn)
    critical = 2 * math.sqrt(stiffness[ROLL, ROLL] * (mass[ROLL, ROLL] + a44))
    b = damping.copy()
    b[..., ROLL, ROLL] += roll_damping * critical
    w = omega_e[..., None, None]
    z = -w ** 2 * (mass + added) - 1j * w * b + stiffness
    return np.linalg.solve(z, force[..., None])[..., 0], 2 * math.pi / wn


def _at(omega, values, w):
    """values (...) at frequencies omega (...), nearest to w (the database's grid)."""
    flat_w, flat_v = np.ravel(omega), np.ravel(values)
    return float(flat_v[np.argmin(np.abs(flat_w - w))])


def _natural_roll(omega, mass, added, stiffness):
    """The roll's natural frequency rad/s, sqrt(C44 / (I44 + A44(w))) solved on the grid."""
    w = math.sqrt(stiffness[ROLL, ROLL] / mass[ROLL, ROLL])
    for _ in range(20):
        w = math.sqrt(stiffness[ROLL, ROLL] / (mass[ROLL, ROLL] + _at(omega, added[..., ROLL,
                                                                                  ROLL], w)))
    return w


def _mass_matrix(mass_matrix, where) -> np.ndarray:
    """The 6x6 mass matrix given beside BEM data that hold none (WAMIT, BEMIO)."""
    mass = np.asarray(mass_matrix, float)
    if mass.shape != (6, 6):
        _fail(where, f"the mass matrix must be 6 x 6, got {mass.shape}")
    return mass


def _at_rest(omega, mass, added, damping, stiffness, force, roll_damping):
    """_motions at zero speed: the radiation (nw, 6, 6), the same at every heading, met at the
    wave frequency omega (nw,); force (nw, nh, 6). Returns (xi (nw, nh, 6), natural roll
    period s)."""
    nw, nh = force.shape[:2]
    we = np.broadcast_to(np.asarray(omega)[:, None], (nw, nh))
    a = np.broadcast_to(added[:, None], (nw, nh, 6, 6))
    b = np.broadcast_to(damping[:, None], (nw, nh, 6, 6))
    return _motions(we, mass, a, b, stiffness, force, roll_damping)


def _particulars(mass, stiffness, rho, g, draught, kg):
    m = float(mass[0, 0])
    volume = m / rho
    return {"mass": m, "volume": volume, "gm": float(stiffness[ROLL, ROLL]) / (rho * g * volume),
            "draught": float(draught), "kg": float(kg), "rho": rho, "g": g}


def _half_headings(beta):
    """The indices of the headings in [0, pi] (beta rad, any range) and those headings, sorted
    (ResponseTable checks that they reach both ends)."""
    b = np.mod(np.asarray(beta, float), 2 * math.pi)
    keep = np.flatnonzero(b <= math.pi + 1e-9)
    return keep[np.argsort(b[keep])], np.sort(b[keep])


# --- Capytaine ------------------------------------------------------------------------------

def from_capytaine(path, roll_damping: float, kg: float | None = None) -> ResponseTable:
    """A Capytaine dataset (NetCDF as Capytaine writes it: complex values split along a
    ``complex`` dimension) with its inertia_matrix and hydrostatic_stiffness, at rest or with
    forward_speed. Conversion: none; Capytaine's conventions are the table's (e^(-i omega t),
    wave_direction the direction of travel with 0 along +x, the bow; x forward, y port, z up;
    motions about the dataset's rotation_center). At speed the equation of motion is solved at
    the encounter frequency with the radiation coefficients Capytaine solved at it (per heading);
    the BEM's roll damping gets roll_damping x critical of viscous roll damping. kg (m above
    the keel; default the dataset's centre of mass above its draught)."""
    try:
        import xarray as xr
    except ImportError:
        _fail(path, "reading NetCDF needs xarray and h5netcdf (pip install 'mjlander[airwake]')")
    try:
        ds = xr.open_dataset(path, engine="h5netcdf").load()
    except Exception as e:      # xarray and h5netcdf raise many kinds on a bad file
        _fail(path, f"not a NetCDF4 dataset ({type(e).__name__})")
    if "complex" in ds.dims:
        ds = ds.sel(complex="re") + 1j * ds.sel(complex="im")
    for v in ("added_mass", "radiation_damping", "excitation_force", "inertia_matrix",
              "hydrostatic_stiffness"):
        if v not in ds:
            _fail(path, f"no {v!r} (a Capytaine dataset with the body's inertia_matrix and "
                        "hydrostatic_stiffness set before assemble_dataset)")
    dofs = [str(d) for d in ds["influenced_dof"].values]
    want = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    if sorted(dofs) != sorted(want):
        _fail(path, f"influenced_dof: needs the six rigid-body dofs {want}, got {dofs}")
    rho, g = float(np.real(ds["rho"].values)), float(np.real(ds["g"].values))
    speeds = (np.atleast_1d(np.real(ds["forward_speed"].values)).astype(float)
              if "forward_speed" in ds.coords else np.zeros(1))
    omega = np.real(ds["omega"].values).astype(float)
    keep, beta = _half_headings(np.real(ds["wave_direction"].values))
    order = dict(influenced_dof=want, radiating_dof=want)
    mass = np.real(ds["inertia_matrix"].sel(order).values)
    stiff = np.real(ds["hydrostatic_stiffness"].sel(order).values)
    out = np.empty((len(speeds), len(omega), len(beta), 6), complex)
    periods = []
    for s, u in enumerate(speeds):
        sub = ds.sel(forward_speed=u) if "forward_speed" in ds.dims else ds
        sub = sub.isel(wave_direction=keep)
        f = sub["excitation_force"].sel(influenced_dof=want).transpose(
            "omega", "wave_direction", "influenced_dof").values
        per_heading = "wave_direction" in sub["added_mass"].dims
        lead = ("omega", "wave_direction") if per_heading else ("omega",)
        a, b = (np.real(sub[v].sel(order).transpose(*lead, "influenced_dof",
                                                    "radiating_dof").values)
                for v in ("added_mass", "radiation_damping"))
        if not per_heading:                   # at rest: the same at every heading
            a = np.broadcast_to(a[:, None], (len(omega), len(beta), 6, 6))
            b = np.broadcast_to(b[:, None], (len(omega), len(beta), 6, 6))
        if np.isnan(a).any() or np.isnan(f).any():
            _fail(path, f"NaN coefficients at forward_speed {u:g} m/s (a problem not solved)")
        w, bb = np.meshgrid(omega, beta, indexing="ij")
        we = np.abs(w - w ** 2 / g * u * np.cos(bb))         # Capytaine's encounter frequency
        xi, period = _motions(we, mass, a, b, stiff, f, roll_damping)
        out[s] = xi
        periods.append(period)
    centre = np.real(ds["center_of_mass"].values) if "center_of_mass" in ds else np.zeros(3)
    draught = float(np.real(ds["draught"].values)) if "draught" in ds else float("nan")
    rc = np.real(ds["rotation_center"].values) if "rotation_center" in ds else centre
    info = _particulars(mass, stiff, rho, g, draught,
                        kg if kg is not None else draught + float(centre[2]))
    info.update(roll_natural_period=periods[0], roll_damping=roll_damping,
                reference_point=[float(x) for x in rc], source=f"Capytaine dataset {path}")
    return ResponseTable(omega, beta, speeds, out, info, where=path)


# --- WAMIT ----------------------------------------------------------------------------------

def _wamit_rows(path, ncol):
    """The rows of a WAMIT file with ncol columns; rows at PER <= 0 (the zero- and infinite-
    frequency limits, which hold fewer columns) are left out."""
    rows = []
    try:
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, start=1):
                parts = line.split()
                if not parts:
                    continue
                try:
                    values = [float(x) for x in parts]
                except ValueError:
                    _fail(path, f"line {n}: a value that is not a number")
                if ncol != 3 and values[0] <= 0:      # .1's PER = -1 / 0 limits
                    continue
                if len(values) < ncol:
                    _fail(path, f"line {n}: {len(values)} columns, a WAMIT file of this kind "
                                f"has {ncol}")
                rows.append(values[:ncol])
    except OSError as e:
        _fail(path, f"cannot read ({e.strerror})")
    except UnicodeDecodeError:
        _fail(path, "not a text file")
    if not rows:
        _fail(path, "no rows")
    return np.array(rows)


def _k(i, j):
    """WAMIT's length exponent of A_ij, B_ij (WAMIT User Manual sec. 4.1): 3 between two
    translations, 4 mixed, 5 between two rotations (i, j: 0-5)."""
    return 3 + (i >= 3) + (j >= 3)


def from_wamit(stem, mass_matrix, draught: float, kg: float, roll_damping: float,
               rho: float = 1025.0, g: float = 9.81, length: float = 1.0,
               motions: bool = False) -> ResponseTable:
    """WAMIT's .1 (added mass and damping), .3 (excitation) and .hst (hydrostatics) at stem,
    with the 6x6 mass matrix (kg, kg m, kg m^2 about the same point), at rest (WAMIT's files
    here are zero-speed). Conversion (WAMIT User Manual sec. 4): A = Abar rho L^k, B = Bbar rho
    omega L^k (k: 3, 4, 5), F = Xbar rho g L^m (m: 2 for forces, 3 for moments), C = Cbar rho g
    L^(k-1); WAMIT's e^(+i omega t) is Capytaine's conjugate, so F = conj(Xbar) ...; PER is the
    period 2 pi / omega s; BETA the direction of travel in deg from +x (the table's beta).
    I, J: force mode, motion mode. (Capytaine's export writes .hst with the exponents of A; they
    agree at its L = 1.) draught, kg: m (the heel's particulars, not in the files).

    motions: take the motions from WAMIT's own .4 (read_wamit_4) instead of solving them here:
    then they hold whatever damping the WAMIT run had (its external damping), and roll_damping
    is only the heel's oscillator's; the .1, .3 and .hst still give the particulars and the
    natural roll period, and the .4 must cover the .3's periods and headings."""
    stem = str(stem)
    r1 = _wamit_rows(stem + ".1", 5)
    r3 = _wamit_rows(stem + ".3", 7)
    rh = _wamit_rows(stem + ".hst", 3)
    mass = _mass_matrix(mass_matrix, stem)
    per = np.unique(r1[:, 0])
    omega = np.sort(2 * math.pi / per)
    nw = len(omega)
    a, b = np.zeros((nw, 6, 6)), np.zeros((nw, 6, 6))
    idx = {p: nw - 1 - k for k, p in enumerate(per)}   # increasing omega
    for p, i, j, av, bv in r1[:, :5]:
        i, j = int(i) - 1, int(j) - 1
        if not (0 <= i < 6 and 0 <= j < 6):
            _fail(stem + ".1", f"mode {i + 1}, {j + 1}: only the six rigid-body modes")
        k = idx[p]
        w = 2 * math.pi / p
        a[k, i, j] = av * rho * length ** _k(i, j)
        b[k, i, j] = bv * rho * w * length ** _k(i, j)
    c = np.zeros((6, 6))
    for i, j, cv in rh[:, :3]:
        i, j = int(i) - 1, int(j) - 1
        c[i, j] = cv * rho * g * length ** (_k(i, j) - 1)
    betas_deg = np.unique(r3[:, 1])
    keep, beta = _half_headings(np.radians(betas_deg))
    bidx = {round(float(betas_deg[k]), 6): n for n, k in enumerate(keep)}
    f = np.full((nw, len(beta), 6), np.nan, complex)
    for p, bd, i, _, _, re, im in r3[:, :7]:
        n = bidx.get(round(float(bd), 6))
        if n is None or p not in idx:
            continue
        i = int(i) - 1
        f[idx[p], n, i] = np.conj(re + 1j * im) * rho * g * length ** (2 + (i >= 3))
    if np.isnan(f).any():
        _fail(stem + ".3", "the excitation does not cover every (period, heading, mode) of the "
                           ".1 file's periods and its headings in [0, 180] deg")
    xi, period = _at_rest(omega, mass, a, b, c, f, roll_damping)
    source = f"WAMIT {stem}.1/.3/.hst"
    if motions:
        xi = read_wamit_4(stem + ".4", omega, beta, length)
        source = f"WAMIT {stem}.4 (particulars from .1/.3/.hst)"
    info = _particulars(mass, c, rho, g, draught, kg)
    info.update(roll_natural_period=period, roll_damping=roll_damping, source=source)
    return ResponseTable(omega, beta, [0.0], xi[None], info, where=stem)


def read_wamit_4(path, omega, beta, length: float = 1.0):
    """WAMIT's motion RAOs (.4: PER, BETA deg, I, |xi|, phase deg, Re, Im) on the grid omega
    rad/s x beta rad (beta in [0, pi]; the file may hold more headings), (nw, nh, 6) complex in
    the table's convention. Conversion (WAMIT User Manual sec. 4, the nondimensional motions
    xibar_i = xi_i / (A / L^n), n = 0 for the translations and 1 for the rotations): per metre
    of wave amplitude xi = conj(Re + i Im) / L^n (WAMIT's e^(+i omega t) conjugated; a phase
    lead in WAMIT's convention is a lag in the table's). The phase is Re and Im's; the |xi| and
    phase columns are checked against them (a file edited in one and not the other)."""
    rows = _wamit_rows(path, 7)
    nw, nh = len(omega), len(beta)
    per = 2 * math.pi / np.asarray(omega)
    xi = np.full((nw, nh, 6), np.nan, complex)
    for n, (p, bd, i, mod, phase, re, im) in enumerate(rows, start=1):
        i = int(i) - 1
        if not 0 <= i < 6:
            _fail(path, f"row {n}: mode {i + 1}, only the six rigid-body modes")
        b = math.radians(bd) % (2 * math.pi)
        k = np.flatnonzero(np.abs(per - p) <= 1e-5 * p)
        j = np.flatnonzero(np.abs(beta - b) <= 1e-6)
        if not len(k) or not len(j):
            continue
        h = re + 1j * im
        if abs(abs(h) - mod) > 1e-3 * max(mod, 1e-12) + 1e-9:
            _fail(path, f"row {n}: |xi| = {mod:g} but Re, Im give {abs(h):g}")
        off = (phase - math.degrees(np.angle(h)) + 180.0) % 360.0 - 180.0
        if abs(h) > 0 and abs(off) > 0.05:         # WAMIT writes the phase to 3 decimals
            _fail(path, f"row {n}: phase {phase:g} deg but Re, Im give "
                        f"{math.degrees(np.angle(h)):.3f} deg")
        xi[k[0], j[0], i] = np.conj(h) / length ** (i >= 3)
    if np.isnan(xi).any():
        k, j, i = np.argwhere(np.isnan(xi))[0]
        _fail(path, f"no motion at PER {per[k]:.6g} s, BETA {math.degrees(beta[j]):g} deg, "
                    f"mode {i + 1} (the .4 must cover the .3's periods and headings 0-180 deg)")
    return xi


# --- WEC-Sim BEMIO HDF5 -------------------------------------------------------------------

def _h5(f, key, path):
    if key not in f:
        _fail(path, f"no {key!r} (a BEMIO .h5 as WEC-Sim's writeBEMIOH5 writes it)")
    v = f[key][()]
    return v.decode() if isinstance(v, bytes) else v


def from_bemio(path, mass_matrix, draught: float, kg: float, roll_damping: float,
               body: int = 1) -> ResponseTable:
    """One body of a WEC-Sim BEMIO HDF5 file (read_bemio has the layout and the conversion)
    with the 6x6 mass matrix about the point the coefficients are about (BEMIO holds only the
    displaced volume), at rest; its motions solved with roll_damping x critical of viscous roll
    damping added; draught, kg m (the heel's particulars)."""
    d = read_bemio(path, body)
    keep, beta = _half_headings(np.radians(d["wave_dir_deg"]))
    mass = _mass_matrix(mass_matrix, path)
    omega = d["omega"]
    xi, period = _at_rest(omega, mass, d["added_mass"], d["radiation_damping"], d["stiffness"],
                          d["force"][:, keep], roll_damping)
    info = _particulars(mass, d["stiffness"], d["rho"], d["g"], draught, kg)
    info.update(roll_natural_period=period, roll_damping=roll_damping,
                source=f"BEMIO {path} body{body}")
    if d["left_out"]:
        info["note"] = d["left_out"]
    return ResponseTable(omega, beta, [0.0], xi[None], info, where=path)


def read_bemio(path, body: int = 1) -> dict:
    """The dimensional coefficients of one body of a WEC-Sim BEMIO HDF5 file (WEC-Sim's
    writeBEMIOH5.m, or the Python bemio's write_hdf5): omega rad/s (nw,) increasing,
    wave_dir_deg (nh,), added_mass kg.. and radiation_damping (nw, 6, 6), force N per m (nw,
    nh, 6) in the table's e^(-i omega t), stiffness (6, 6), rho, g, left_out (a note, or "").

    Layout as h5py sees it (both writers): w (nw), wave_dir deg (the Python writer's 'rad'
    attribute notwithstanding), bodyK/hydro_coeffs/added_mass/all and radiation_damping/all
    (rows the body's dofs, columns every body's, nw), excitation/re, im (the body's dofs, nh,
    nw), linear_restoring_stiffness (6, 6); the body's columns from properties/dof_start
    (1-based) where present. Conversion: unless simulation_parameters/scaled is true the
    coefficients are WAMIT's normalisation (WEC-Sim's normalizeBEM.m; bodyClass.m puts the
    dimensions back the same way): A = Abar rho, B = Bbar rho omega, F = Xbar rho g, C = Cbar
    rho g; the time convention is WAMIT's e^(+i omega t) (readCAPYTAINE.m negates Capytaine's
    imaginary parts, readNEMOH.m its phases), so F = conj(re + i im); wave_dir is the direction
    of travel with 0 along +x (the table's beta). The first six dofs are the rigid body's
    (generalised modes are left out). The simulator's sea is deep water: at a finite depth d
    the frequencies whose waves are longer than 2 d are left out (said in left_out)."""
    try:
        import h5py
    except ImportError:
        _fail(path, "reading a BEMIO .h5 needs h5py (pip install 'mjlander[airwake]')")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        _fail(path, f"not an HDF5 file ({str(e).splitlines()[0]})")
    with f:
        b = f"body{body}"
        if b not in f:
            bodies = sorted(k for k in f if k.startswith("body"))
            _fail(path, f"no {b} (the file holds {', '.join(bodies) or 'no bodies'})")
        w = np.ravel(_h5(f, "simulation_parameters/w", path)).astype(float)
        deg = np.ravel(_h5(f, "simulation_parameters/wave_dir", path)).astype(float)
        rho = float(np.ravel(_h5(f, "simulation_parameters/rho", path))[0])
        g = float(np.ravel(_h5(f, "simulation_parameters/g", path))[0])
        scaled = "simulation_parameters/scaled" in f and bool(
            np.ravel(f["simulation_parameters/scaled"][()])[0])
        depth = (_h5(f, "simulation_parameters/water_depth", path)
                 if "simulation_parameters/water_depth" in f else "infinite")
        c = f"{b}/hydro_coeffs/"
        a = np.asarray(_h5(f, c + "added_mass/all", path), float)
        bb = np.asarray(_h5(f, c + "radiation_damping/all", path), float)
        re = np.asarray(_h5(f, c + "excitation/re", path), float)
        im = np.asarray(_h5(f, c + "excitation/im", path), float)
        k = np.asarray(_h5(f, c + "linear_restoring_stiffness", path), float)
        start = (int(np.ravel(f[f"{b}/properties/dof_start"][()])[0]) - 1
                 if f"{b}/properties/dof_start" in f else 6 * (body - 1))
    nw, nh = len(w), len(deg)
    for name, v, want in (("added_mass/all", a, (None, None, nw)),
                          ("radiation_damping/all", bb, (None, None, nw)),
                          ("excitation/re", re, (None, nh, nw)),
                          ("excitation/im", im, (None, nh, nw))):
        if v.ndim != 3 or any(x is not None and v.shape[n] != x for n, x in enumerate(want)) \
                or v.shape[0] < 6 or ("all" in name and v.shape[1] < start + 6):
            _fail(path, f"{c}{name}: shape {v.shape}, expected (the body's dofs >= 6, "
                        f"{'every dof' if 'all' in name else 'headings ' + str(nh)}, "
                        f"frequencies {nw})")
    if k.shape[0] < 6 or k.shape[1] < 6:
        _fail(path, f"{c}linear_restoring_stiffness: shape {k.shape}, expected (6, 6)")
    for name, v in (("added_mass", a), ("radiation_damping", bb), ("excitation", re + im),
                    ("linear_restoring_stiffness", k), ("w", w), ("wave_dir", deg)):
        if not np.all(np.isfinite(v)):
            _fail(path, f"{name}: NaN or infinite values (a problem not solved)")
    if np.any(w <= 0) or len(np.unique(w)) != nw:
        _fail(path, "simulation_parameters/w: frequencies must be positive and distinct")
    keep = np.ones(nw, bool)
    left_out = ""
    if not isinstance(depth, str):
        d = float(np.ravel(depth)[0])
        if math.isfinite(d):
            keep = 2 * math.pi * g / w ** 2 <= 2 * d           # deep water: d >= lambda / 2
            if not keep.any():
                _fail(path, f"water_depth {d:g} m: every wave of the file is longer than "
                            "twice the depth; the simulator's sea is deep water")
            if not keep.all():
                left_out = (f"{int((~keep).sum())} frequencies under {w[keep].min():.3g} "
                            f"rad/s left out: their waves feel the {d:g} m bottom (the "
                            "simulator's sea is deep water)")
    order = np.flatnonzero(keep)[np.argsort(w[keep])]
    cols = slice(start, start + 6)
    added = np.moveaxis(a[:6, cols, :], -1, 0)[order]
    damping = np.moveaxis(bb[:6, cols, :], -1, 0)[order]
    force = (re[:6] + 1j * im[:6]).transpose(2, 1, 0)[order]          # (nw, nh, 6)
    stiff = k[:6, :6].copy()
    omega = w[order]
    if not scaled:
        added, damping = added * rho, damping * rho * omega[:, None, None]
        force, stiff = force * rho * g, stiff * rho * g
    return dict(omega=omega, wave_dir_deg=deg, added_mass=added, radiation_damping=damping,
                force=np.conj(force), stiffness=stiff, rho=rho, g=g, left_out=left_out)


# --- RAO CSV ------------------------------------------------------------------------------

CSV_COLUMNS = ("speed", "omega", "heading_deg", "dof", "amplitude", "phase_deg")
CSV_CONVENTIONS = {
    "phase": ("lag", "lead"),
    "heading": ("toward", "from"),
    "rotation_units": ("deg", "rad"),
    "axes": ("z-up", "z-down"),
}


def from_rao_csv(path) -> ResponseTable:
    """An RAO table in CSV: the columns CSV_COLUMNS (speed m/s, omega the wave frequency rad/s,
    heading_deg, dof one of surge sway heave roll pitch yaw, amplitude m/m or rotation unit per
    m, phase_deg), one row per (speed, omega, heading, dof) with every combination present, and
    header comments ``# key: value`` that state the conventions (CSV_CONVENTIONS, each required)
    and the particulars (NEEDED). Conversions to the table's:

      phase lag  (motion a cos(omega_e t - phi)): H = a e^(+i phi)
      phase lead (motion a cos(omega_e t + phi)): H = a e^(-i phi)
      heading toward (the waves' direction of travel off the bow, 0 following, 180 head seas,
        90 travelling to port): beta = heading; from (where they come from, 0 head seas, 90
        from starboard): beta = 180 deg - heading
      rotation_units deg: rad = deg x pi / 180
      axes z-down (x forward, y to starboard, z down): sway, heave, pitch and yaw change sign

    the phase being taken against the wave's crest at the reference point."""
    meta, header, rows = {}, None, []
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                s = line.strip()
                if not s:
                    continue
                if s.startswith("#"):
                    key, sep, value = s[1:].partition(":")
                    if sep:
                        meta[key.strip()] = value.strip()
                    continue
                if header is None:
                    header = [c.strip() for c in s.split(",")]
                    continue
                rows.append([c.strip() for c in s.split(",")])
    except OSError as e:
        _fail(path, f"cannot read ({e.strerror})")
    except UnicodeDecodeError:
        _fail(path, "not a UTF-8 text file")
    if header is None or not rows:
        _fail(path, "no header and rows")
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        _fail(path, f"no column {missing[0]!r} (the header is {', '.join(header)})")
    for key, allowed in CSV_CONVENTIONS.items():
        if key not in meta:
            _fail(path, f"no '# {key}: ...' line (one of {', '.join(allowed)}): the conventions "
                        "are stated, never guessed")
        if meta[key] not in allowed:
            _fail(path, f"{key}: must be one of {', '.join(allowed)}, got {meta[key]!r}")
    info = {}
    for key in NEEDED:
        if key not in meta:
            _fail(path, f"no '# {key}: ...' line (the particulars: {', '.join(NEEDED)})")
        try:
            info[key] = float(meta[key])
        except ValueError:
            _fail(path, f"{key}: expected a number, got {meta[key]!r}")
    if "reference_point" in meta:
        try:
            info["reference_point"] = [float(x) for x in meta["reference_point"].split(",")]
        except ValueError:
            _fail(path, f"reference_point: expected x, y, z in m, got {meta['reference_point']!r}")
    col = {c: header.index(c) for c in CSV_COLUMNS}
    speed, omega, hd, amp, ph, dof = [], [], [], [], [], []
    for n, r in enumerate(rows, start=1):
        if len(r) != len(header):
            _fail(path, f"row {n}: {len(r)} values under a header of {len(header)}")
        try:
            speed.append(float(r[col["speed"]]))
            omega.append(float(r[col["omega"]]))
            hd.append(float(r[col["heading_deg"]]))
            amp.append(float(r[col["amplitude"]]))
            ph.append(float(r[col["phase_deg"]]))
        except ValueError:
            _fail(path, f"row {n}: a value that is not a number")
        d = r[col["dof"]].lower()
        if d not in DOFS:
            _fail(path, f"row {n}: dof must be one of {', '.join(DOFS)}, got {r[col['dof']]!r}")
        dof.append(DOFS.index(d))
    speed, omega, hd, amp, ph = (np.array(a) for a in (speed, omega, hd, amp, ph))
    dof = np.array(dof)
    if not np.all(np.isfinite(np.r_[speed, omega, hd, amp, ph])) or np.any(amp < 0):
        _fail(path, "amplitudes must be >= 0 and every value finite")
    beta_deg = hd if meta["heading"] == "toward" else 180.0 - hd
    if np.any(beta_deg < -1e-9) or np.any(beta_deg > 180 + 1e-9):
        _fail(path, "heading_deg: the table covers one side, 0 to 180 deg")
    h = amp * np.exp((1j if meta["phase"] == "lag" else -1j) * np.radians(ph))
    rot = dof >= 3
    if meta["rotation_units"] == "deg":
        h = np.where(rot, np.radians(1.0) * h, h)
    if meta["axes"] == "z-down":
        h = np.where(np.isin(dof, (1, 2, 4, 5)), -h, h)
    axes = [np.unique(np.round(a, 9)) for a in (speed, omega, beta_deg)]
    shape = tuple(len(a) for a in axes) + (6,)
    if int(np.prod(shape)) != len(rows):
        _fail(path, f"{len(rows)} rows do not fill the table of {' x '.join(map(str, shape))} "
                    "(speeds x frequencies x headings x dofs): each once")
    i = [np.searchsorted(a, np.round(v, 9)) for a, v in zip(axes, (speed, omega, beta_deg))]
    flat = np.ravel_multi_index((*i, dof), shape)
    if len(np.unique(flat)) != len(flat):
        _fail(path, "a (speed, omega, heading, dof) appears twice")
    t = np.empty(shape, complex)
    t.ravel()[flat] = h
    info["source"] = f"RAO CSV {path}"
    return ResponseTable(axes[1], np.radians(axes[2]), axes[0], t, info, where=path)


def to_rao_csv(table: ResponseTable, path, phase="lag", heading="toward", rotation_units="rad",
               axes="z-up") -> None:
    """Write table as an RAO CSV in the conventions given (the inverse of from_rao_csv)."""
    lines = [f"# phase: {phase}", f"# heading: {heading}", f"# rotation_units: {rotation_units}",
             f"# axes: {axes}"] + [f"# {k}: {float(table.info[k])!r}" for k in NEEDED]
    lines.append(",".join(CSV_COLUMNS))
    for s, u in enumerate(table.speed):
        for i, w in enumerate(table.omega):
            for j, b in enumerate(table.heading):
                hd = math.degrees(b) if heading == "toward" else 180.0 - math.degrees(b)
                for k, d in enumerate(DOFS):
                    h = table.transfer[d][s, i, j]
                    if axes == "z-down" and k in (1, 2, 4, 5):
                        h = -h
                    if rotation_units == "deg" and k >= 3:
                        h = h * math.degrees(1.0)
                    phi = math.degrees(np.angle(h)) * (1 if phase == "lag" else -1)
                    lines.append(f"{float(u)!r},{float(w)!r},{float(hd)!r},{d},"
                                 f"{float(abs(h))!r},{float(phi)!r}")
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
