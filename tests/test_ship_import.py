"""Bring your own ship (issue 29; mjlander.world.ship.response_table, `mjlander ship import`): a
Capytaine dataset read directly and through Capytaine's own WAMIT export gives the same table;
the importers' conventions undo each other; an imported ship's long-wave limits are the
physics'; a landing, a Monte Carlo and an envelope fly on it; bad files are one line.

The data (tests/data/, scripts/capytaine_example.py): a 40 m Wigley hull (beam 6 m, draught 2.5
m, KG 2.0 m) solved by Capytaine 3.0 at 12 frequencies (0.5-2.7 rad/s) x 5 headings, at rest
(capytaine_wigley40_zero.nc and its WAMIT export wamit_wigley40.1/.3/.hst) and at 0 and 4 m/s
(capytaine_wigley40_speed.nc, Capytaine's forward_speed)."""

import math
from pathlib import Path

import numpy as np
import pytest

from mjlander.app.cli import main
from mjlander.config import ConfigError
from mjlander.world.ship import response_table as rt
from mjlander.world.ship.hydrodynamics import DOFS

DATA = Path(__file__).parent / "data"
ZERO, SPEED = DATA / "capytaine_wigley40_zero.nc", DATA / "capytaine_wigley40_speed.nc"
WAMIT = DATA / "wamit_wigley40"


def _wamit(roll_damping=0.05):
    z = rt.from_capytaine(ZERO, roll_damping)
    mass = np.loadtxt(DATA / "wamit_wigley40_mass.csv", delimiter=",")
    return rt.from_wamit(WAMIT, mass, z.info["draught"], z.info["kg"], roll_damping)


def test_a_capytaine_dataset_and_its_wamit_export_give_the_same_table():
    direct, wamit = rt.from_capytaine(ZERO, 0.05), _wamit()
    assert direct.omega == pytest.approx(wamit.omega, rel=1e-6)   # PER to 7 digits
    assert np.array_equal(direct.heading, wamit.heading)
    for d in DOFS:
        a, b = direct.transfer[d], wamit.transfer[d]
        # the export's 7 significant digits, amplified near the roll resonance: 0.7 %
        assert np.abs(a - b).max() <= 0.01 * np.abs(a).max() + 1e-9, d
    assert wamit.natural_roll_period() == pytest.approx(direct.natural_roll_period(), rel=1e-4)
    # and the dataset solved at 0 and 4 m/s holds the same table at rest
    moving = rt.from_capytaine(SPEED, 0.05)
    assert list(moving.speed) == [0.0, 4.0]
    for d in DOFS:
        assert moving.transfer[d][0] == pytest.approx(direct.transfer[d][0], abs=1e-9)


def test_the_imported_ship_follows_long_waves_and_meets_them_at_the_encounter_frequency():
    t = rt.from_capytaine(SPEED, 0.05)
    head = len(t.heading) - 1                           # 180 deg: head seas
    w = t.omega[0]                                      # 0.5 rad/s: a 247 m wave, 6 x the hull
    k = w * w / 9.81
    # at rest a long wave lifts the hull with it and tilts it with its slope
    assert abs(t.transfer["heave"][0, 0, head]) == pytest.approx(1.0, abs=0.06)
    assert abs(t.transfer["pitch"][0, 0, head]) == pytest.approx(k, rel=0.12)
    # port-starboard symmetry: no sway, roll or yaw in head and following seas
    for d in ("sway", "roll", "yaw"):
        assert np.abs(t.transfer[d][:, :, [0, head]]).max() < 1e-6 * np.abs(t.transfer[d]).max()
    # the roll resonance of a beam sea sits at the table's natural period
    beam = int(np.argmin(np.abs(t.heading - math.pi / 2)))
    wr = t.omega[np.argmax(np.abs(t.transfer["roll"][0, :, beam]))]
    assert 2 * math.pi / wr == pytest.approx(t.natural_roll_period(), rel=0.12)


def test_the_importer_solves_the_motions_as_capytaine_does_at_rest_and_at_speed():
    # the peer: Capytaine's own cpt.post_pro.rao of the same datasets (no viscous damping; at
    # 4 m/s at the encounter frequency with the radiation solved per heading), which
    # scripts/capytaine_example.py saved beside them
    peer = np.load(DATA / "capytaine_wigley40_rao.npz")
    for path, key in ((ZERO, "zero"), (SPEED, "speed")):
        t = rt.from_capytaine(path, 0.0)
        ours = np.stack([t.transfer[d] for d in DOFS], axis=-1)
        assert ours.shape == peer[key].shape
        assert np.abs(ours - peer[key]).max() < 1e-9 * np.abs(peer[key]).max()
    # at 4 m/s the hull meets the waves at other frequencies: the tables differ
    assert np.abs(peer["speed"][1] - peer["speed"][0]).max() > 0.1


@pytest.mark.parametrize("conventions", [
    dict(phase="lag", heading="toward", rotation_units="rad", axes="z-up"),
    dict(phase="lead", heading="from", rotation_units="deg", axes="z-down"),
    dict(phase="lead", heading="toward", rotation_units="deg", axes="z-up"),
])
def test_an_rao_csv_in_any_stated_convention_reads_back_the_same_table(tmp_path, conventions):
    table = rt.from_capytaine(SPEED, 0.05)
    path = tmp_path / "rao.csv"
    rt.to_rao_csv(table, path, **conventions)
    back = rt.from_rao_csv(path)
    for d in DOFS:
        assert back.transfer[d] == pytest.approx(table.transfer[d], abs=1e-12)
    assert back.info["gm"] == table.info["gm"]


def test_the_conventions_mean_what_they_say(tmp_path):
    # one row of each meaning: a heave that lags the crest by 30 deg is a cos(w t - 30 deg):
    # Re(H e^(-i w t)) with H = a e^(+i 30 deg); a pitch of 2 deg/m with z down is -2 deg/m up
    table = rt.from_capytaine(ZERO, 0.05)
    path = tmp_path / "rao.csv"
    rt.to_rao_csv(table, path, phase="lag", heading="from", rotation_units="deg", axes="z-down")
    text = path.read_text().splitlines()
    row = next(r for r in text if r.count(",") == 5 and ",heave," in r and
               r.split(",")[2] == "0.0")                   # from ahead: head seas
    u, w, hd, _, a, phi = row.split(",")
    h = table.transfer["heave"][0, np.argmin(np.abs(table.omega - float(w))), -1]
    assert float(a) == pytest.approx(abs(h)) and float(phi) == pytest.approx(
        math.degrees(np.angle(-h)))      # z down: the heave's sign turned, then its lag
    t = np.linspace(0, 10, 7)
    assert np.real(-h * np.exp(-1j * float(w) * t)) == pytest.approx(
        float(a) * np.cos(float(w) * t - math.radians(float(phi))))


def test_wamits_zero_and_infinite_frequency_rows_are_read_past(tmp_path):
    # WAMIT writes PER = -1 and 0 (the zero- and infinite-frequency added mass) with four
    # columns, no damping; Capytaine's export leaves them out: the table is the same with them
    for ext in (".3", ".hst"):
        (tmp_path / f"w{ext}").write_text((DATA / f"wamit_wigley40{ext}").read_text())
    limits = "".join(f"{p:12.6e}\t{i:5d}\t{j:5d}\t{0.5:12.6e}\n" for p in (-1.0, 0.0)
                     for i in range(1, 7) for j in range(1, 7))
    (tmp_path / "w.1").write_text(limits + (DATA / "wamit_wigley40.1").read_text())
    z = rt.from_capytaine(ZERO, 0.05)
    mass = np.loadtxt(DATA / "wamit_wigley40_mass.csv", delimiter=",")
    a = rt.from_wamit(tmp_path / "w", mass, z.info["draught"], z.info["kg"], 0.05)
    b = _wamit()
    assert np.array_equal(a.transfer["roll"], b.transfer["roll"])
    (tmp_path / "w.1").write_text("1.0 1 1 0.5 x\n")
    with pytest.raises(ConfigError, match="line 1: a value that is not a number"):
        rt.from_wamit(tmp_path / "w", mass, 2.5, 2.0, 0.05)


def _write_wamit_4(path, xi, omega, beta_deg, length=1.0):
    """A WAMIT .4 by hand (WAMIT User Manual sec. 4: PER, BETA, I, |xibar|, phase, Re, Im of
    xibar = xi / (A / L^n), e^(+i omega t)) from motions xi (nw, nh, 6) per metre of wave in the
    table's e^(-i omega t): the reference writer the importer's conversion is checked against."""
    lines = []
    for k, w in enumerate(omega):
        for j, b in enumerate(beta_deg):
            for i in range(6):
                x = np.conj(xi[k, j, i]) * length ** (i >= 3)
                lines.append(f"{2 * math.pi / w:13.6e} {b:11.6f} {i + 1:5d} {abs(x):13.6e} "
                             f"{math.degrees(np.angle(x)):11.3f} {x.real:13.6e} {x.imag:13.6e}")
    Path(path).write_text("\n".join(lines) + "\n")


def test_wamits_own_motions_read_from_its_4_file(tmp_path):
    # the peer's motions (Capytaine's cpt.post_pro.rao, no viscous damping) written as WAMIT
    # writes a .4 beside Capytaine's .1/.3/.hst export: read back as the peer's to 7 digits, and
    # within the export's 0.7 % of the motions solved from the .1/.3/.hst
    peer = np.load(DATA / "capytaine_wigley40_rao.npz")["zero"][0]
    z = rt.from_capytaine(ZERO, 0.0)
    mass = np.loadtxt(DATA / "wamit_wigley40_mass.csv", delimiter=",")
    for ext in (".1", ".3", ".hst"):
        (tmp_path / f"w{ext}").write_text((DATA / f"wamit_wigley40{ext}").read_text())
    _write_wamit_4(tmp_path / "w.4", peer, z.omega, np.degrees(z.heading))
    read = rt.from_wamit(tmp_path / "w", mass, 2.5, 2.0, 0.0, motions=True)
    solved = rt.from_wamit(tmp_path / "w", mass, 2.5, 2.0, 0.0)
    assert "WAMIT" in read.info["source"] and ".4" in read.info["source"]
    for k, d in enumerate(DOFS):
        assert np.abs(read.transfer[d][0] - peer[..., k]).max() <= 2e-6 * np.abs(peer).max(), d
        a, b = read.transfer[d], solved.transfer[d]
        assert np.abs(a - b).max() <= 0.01 * np.abs(a).max() + 1e-9, d
    # the rotations are per L of the wave amplitude: a run at ULEN = 3 m reads the same motion
    _write_wamit_4(tmp_path / "w3.4", peer, z.omega, np.degrees(z.heading), length=3.0)
    three = rt.read_wamit_4(tmp_path / "w3.4", z.omega, z.heading, length=3.0)
    assert np.abs(three - peer).max() <= 2e-6 * np.abs(peer).max()
    # a .4 whose columns disagree, or one that leaves a heading out, is one line
    text = (tmp_path / "w.4").read_text().splitlines()
    f = text[2].split()
    f[3] = f"{2 * float(f[3]) + 1:13.6e}"
    (tmp_path / "w.4").write_text("\n".join([text[0], text[1], " ".join(f)] + text[3:]))
    with pytest.raises(ConfigError, match=r"w.4: row 3: \|xi\| = .* but Re, Im give"):
        rt.from_wamit(tmp_path / "w", mass, 2.5, 2.0, 0.0, motions=True)
    (tmp_path / "w.4").write_text("\n".join(r for r in text if " 45.000000 " not in r))
    with pytest.raises(ConfigError, match="no motion at PER .* BETA 45 deg, mode 1"):
        rt.from_wamit(tmp_path / "w", mass, 2.5, 2.0, 0.0, motions=True)
    # the command: the .4 named takes WAMIT's motions
    _write_wamit_4(tmp_path / "w.4", peer, z.omega, np.degrees(z.heading))
    np.savetxt(tmp_path / "m.csv", mass, delimiter=",")
    assert main(["ship", "import", str(tmp_path / "w.4"), "--mass-matrix", str(tmp_path /
                 "m.csv"), "--draught", "2.5", "--kg", "2.0", "--roll-damping", "0.0", "--out",
                 str(tmp_path / "w4.npz")]) == 0
    table = rt.ResponseTable.load(tmp_path / "w4.npz")
    assert np.array_equal(table.transfer["roll"], read.transfer["roll"])


def _capytaine_coefficients(path):
    """The zero-speed dataset's A, B (nw, 6, 6), F (nw, nh, 6) (e^(-i omega t)), C, omega, the
    headings deg, rho, g, straight from the NetCDF (the peer data the BEMIO files are made of)."""
    import xarray as xr

    ds = xr.open_dataset(path, engine="h5netcdf").load()
    ds = ds.sel(complex="re") + 1j * ds.sel(complex="im")
    want = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    order = dict(influenced_dof=want, radiating_dof=want)
    a, b = (np.real(ds[v].sel(order).transpose("omega", "influenced_dof",
                                                "radiating_dof").values)
            for v in ("added_mass", "radiation_damping"))
    f = ds["excitation_force"].sel(influenced_dof=want).transpose(
        "omega", "wave_direction", "influenced_dof").values
    c = np.real(ds["hydrostatic_stiffness"].sel(order).values)
    return (a, b, f, c, np.real(ds["omega"].values), np.degrees(np.real(
        ds["wave_direction"].values)), float(np.real(ds["rho"].values)),
        float(np.real(ds["g"].values)))


def _write_bemio(path, flavour="matlab", bodies=1):
    """A BEMIO .h5 by hand, as h5py sees the files WEC-Sim's writeBEMIOH5.m writes ("matlab":
    (n, 1) columns, coefficients normalised as WAMIT's, scaled 0, the body's rows x every
    body's columns x frequency, properties/dof_start) or the Python bemio's write_hdf5
    ("python": 1-D vectors, scaled true: dimensional, no dof_start, frequencies as the BEM
    code left them, here decreasing); e^(+i omega t), wave_dir deg. With bodies=2 the hull is
    body2 and its coupling columns to body1 are filled with nonsense."""
    import h5py

    a, b, f, c, w, deg, rho, g = _capytaine_coefficients(ZERO)
    x = np.conj(f)                                         # WAMIT's e^(+i omega t)
    if flavour == "matlab":
        a, b, x, c = a / rho, b / (rho * w[:, None, None]), x / (rho * g), c / (rho * g)
        col = (lambda v: np.asarray(v, float).reshape(-1, 1))
    else:
        a, b, x, w = a[::-1], b[::-1], x[::-1], w[::-1]
        col = (lambda v: np.asarray(v, float).ravel())
    n6 = 6 * bodies
    with h5py.File(path, "w") as h:
        h["simulation_parameters/w"] = col(w)
        h["simulation_parameters/T"] = col(2 * np.pi / w)
        h["simulation_parameters/wave_dir"] = col(deg)
        h["simulation_parameters/rho"] = col([rho]) if flavour == "matlab" else rho
        h["simulation_parameters/g"] = col([g]) if flavour == "matlab" else g
        h["simulation_parameters/scaled"] = col([0]) if flavour == "matlab" else True
        h["simulation_parameters/water_depth"] = np.bytes_("infinite")
        h["bem_data/code"] = np.bytes_("CAPYTAINE")
        for k in range(1, bodies + 1):
            am, rd = np.full((6, n6, len(w)), 7e7), np.full((6, n6, len(w)), -3e7)
            am[:, 6 * (k - 1):6 * k] = np.moveaxis(a, 0, -1)      # (6, 6, nw)
            rd[:, 6 * (k - 1):6 * k] = np.moveaxis(b, 0, -1)
            e = x.transpose(2, 1, 0)                               # (6, nh, nw)
            grp = h.create_group(f"body{k}")
            grp["properties/name"] = np.bytes_("wigley40")
            if flavour == "matlab":
                grp["properties/dof_start"] = col([6 * (k - 1) + 1])
            grp["hydro_coeffs/added_mass/all"] = am
            grp["hydro_coeffs/radiation_damping/all"] = rd
            grp["hydro_coeffs/excitation/re"] = e.real
            grp["hydro_coeffs/excitation/im"] = e.imag
            grp["hydro_coeffs/linear_restoring_stiffness"] = c


@pytest.mark.parametrize("flavour, bodies", [("matlab", 1), ("python", 1), ("matlab", 2)])
def test_a_bemio_file_gives_the_capytaine_datasets_table(tmp_path, flavour, bodies):
    # WEC-Sim's BEMIO file of the same Capytaine solution (normalised or dimensional, one body
    # or the second of two) reads as the dataset itself
    _write_bemio(tmp_path / "w.h5", flavour, bodies)
    mass = np.loadtxt(DATA / "wamit_wigley40_mass.csv", delimiter=",")
    direct = rt.from_capytaine(ZERO, 0.05)
    t = rt.from_bemio(tmp_path / "w.h5", mass, 2.5, 2.0, 0.05, body=bodies)
    assert t.omega == pytest.approx(direct.omega, rel=1e-12)
    assert np.array_equal(t.heading, direct.heading)
    for d in DOFS:
        assert np.abs(t.transfer[d] - direct.transfer[d]).max() <= (
            1e-9 * np.abs(direct.transfer[d]).max() + 1e-12), d
    assert t.natural_roll_period() == pytest.approx(direct.natural_roll_period(), rel=1e-9)
    assert t.info["gm"] == pytest.approx(direct.info["gm"], rel=1e-9)


def test_a_real_bemio_file_reads_as_first_principles_say():
    # WEC-Sim's own writer's file (tests/data/README.md): a floating hemisphere, r = 5 m, G 2 m
    # below the waterline, normalised coefficients in e^(+i omega t). Dimensional here:
    d = rt.read_bemio(DATA / "bemio_sphere_extract.h5")
    rho, g, r = d["rho"], d["g"], 5.0
    volume = 2 / 3 * math.pi * r ** 3
    c = d["stiffness"]
    assert c[2, 2] == pytest.approx(rho * g * math.pi * r ** 2, rel=1e-3)     # rho g Awp
    # roll: rho g V GM, GM = z_B + BM - z_G = -3r/8 + 3r/8 + 2 = 2 m (WAMIT's .hst with G)
    assert c[3, 3] == pytest.approx(rho * g * volume * 2.0, rel=1e-3)
    # 200 m of water: the waves over 400 m (under 0.39 rad/s) left out, and said
    assert d["omega"][0] == pytest.approx(0.4, abs=1e-6) and "200 m bottom" in d["left_out"]
    # long waves: the heave force is the crest's (phase 0 in e^(-i omega t)), the surge force
    # the particles' acceleration, a quarter period ahead of the crest (phase -90 deg): WAMIT's
    # phases conjugated, or the surge would be +90
    f = d["force"][0, 0]
    assert math.degrees(np.angle(f[2])) == pytest.approx(0.0, abs=3.0)
    assert math.degrees(np.angle(f[0])) == pytest.approx(-90.0, abs=3.0)
    # and the hemisphere rides a long wave: |heave| -> 1 in phase with it
    w = d["omega"][0]
    a, b = d["added_mass"][0, 2, 2], d["radiation_damping"][0, 2, 2]
    xi = f[2] / (-w ** 2 * (rho * volume + a) - 1j * w * b + c[2, 2])
    assert abs(xi) == pytest.approx(1.0, abs=0.02) and abs(np.angle(xi)) < math.radians(3)


def test_a_bad_bemio_file_is_one_line(tmp_path, capsys):
    import h5py

    mass = np.loadtxt(DATA / "wamit_wigley40_mass.csv", delimiter=",")
    p = tmp_path / "w.h5"
    _write_bemio(p)
    cases = []
    with h5py.File(p, "a") as h:
        del h["simulation_parameters/water_depth"]
        h["simulation_parameters/water_depth"] = np.array([[20.0]])
    # at 20 m the waves over 40 m (under 1.24 rad/s) feel the bottom: left out, and said
    t = rt.from_bemio(p, mass, 2.5, 2.0, 0.05)
    assert t.omega.min() > math.sqrt(2 * math.pi * 9.81 / 40) > t.omega.min() - 0.2
    assert "frequencies under" in t.info["note"] and "20 m bottom" in t.info["note"]
    with h5py.File(p, "a") as h:
        h["simulation_parameters/water_depth"][...] = 2.0
    cases.append(("water_depth 2 m: every wave of the file is longer than twice", 1))
    for says, body in cases + [("no body3 (the file holds body1)", 3)]:
        with pytest.raises(ConfigError) as e:
            rt.from_bemio(p, mass, 2.5, 2.0, 0.05, body=body)
        assert says in str(e.value) and "\n" not in str(e.value)
    _write_bemio(p)
    with h5py.File(p, "a") as h:
        del h["body1/hydro_coeffs/excitation/im"]
    with pytest.raises(ConfigError, match="no 'body1/hydro_coeffs/excitation/im'"):
        rt.from_bemio(p, mass, 2.5, 2.0, 0.05)
    (tmp_path / "x.h5").write_text("not hdf5")
    with pytest.raises(ConfigError, match="x.h5: not an HDF5 file"):
        rt.from_bemio(tmp_path / "x.h5", mass, 2.5, 2.0, 0.05)
    # the command: the format from the name, the mass properties required
    _write_bemio(p)
    np.savetxt(tmp_path / "m.csv", mass, delimiter=",")
    assert main(["ship", "import", str(p), "--roll-damping", "0.05", "--out",
                 str(tmp_path / "a.npz")]) == 2
    assert "--mass-matrix, --draught and --kg: a BEMIO .h5 holds" in capsys.readouterr().err
    assert main(["ship", "import", str(p), "--roll-damping", "0.05", "--mass-matrix",
                 str(tmp_path / "m.csv"), "--draught", "2.5", "--kg", "2.0", "--out",
                 str(tmp_path / "a.npz")]) == 0
    assert rt.is_table(tmp_path / "a.npz")


def _csv(tmp_path, text):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    return p


HEAD = ("# phase: lag\n# heading: toward\n# rotation_units: rad\n# axes: z-up\n# kg: 2\n"
        "# draught: 2.5\n# gm: 0.8\n# mass: 2.7e5\n# roll_natural_period: 5.3\n"
        "# roll_damping: 0.05\nspeed,omega,heading_deg,dof,amplitude,phase_deg\n")
ROWS = "".join(f"0,{w},{b},{d},1,0\n" for w in (0.5, 1.0) for b in (0, 90, 180) for d in DOFS)


@pytest.mark.parametrize("text, says", [
    (HEAD.replace("# phase: lag\n", "") + ROWS, "no '# phase: ...' line (one of lag, lead)"),
    (HEAD.replace("lag", "behind") + ROWS, "phase: must be one of lag, lead, got 'behind'"),
    (HEAD.replace("# gm: 0.8\n", "") + ROWS, "no '# gm: ...' line"),
    (HEAD + ROWS.split("\n", 1)[1], "35 rows do not fill the table of 1 x 2 x 3 x 6"),
    (HEAD + ROWS.replace(",roll,", ",rol,", 1), "row 4: dof must be one of"),
    (HEAD + ROWS.replace(",90,", ",60,"), "heading: must be evenly spaced"),
    (HEAD + "".join(f"0,{w},{b},{d},1,0\n" for w in (0.5, 1.0) for b in (0, 90)
                    for d in DOFS), "heading: must cover 0 to 180 deg"),
    (HEAD + ROWS.replace("0,0.5,0,surge,1,0", "0,0.5,0,surge,-1,0"),
     "amplitudes must be >= 0"),
])
def test_a_bad_rao_csv_is_one_line(tmp_path, text, says):
    with pytest.raises(ConfigError) as e:
        rt.from_rao_csv(_csv(tmp_path, text))
    assert says in str(e.value) and "\n" not in str(e.value)


def test_the_import_command_writes_a_table_and_refuses_what_it_cannot_use(tmp_path, capsys):
    out = tmp_path / "ship.npz"
    assert main(["ship", "import", str(SPEED), "--roll-damping", "0.05", "--out",
                 str(out)]) == 0
    table = rt.ResponseTable.load(out)
    assert list(table.speed) == [0.0, 4.0] and rt.is_table(out)
    capsys.readouterr()
    for argv, says in [
        (["ship", "import", str(SPEED), "--out", str(tmp_path / "b.npz")],
         "--roll-damping: BEM data have no viscous roll damping"),
        (["ship", "import", str(WAMIT) + ".1", "--roll-damping", "0.05", "--out",
          str(tmp_path / "c.npz")], "--mass-matrix, --draught and --kg"),
        (["ship", "import", str(SPEED), "--roll-damping", "0.05", "--out", str(out)],
         "exists; pass --force"),
        (["ship", "import", str(DATA / "README.md"), "--out", str(tmp_path / "d.npz")],
         "cannot tell its format"),
        (["ship", "import", str(WAMIT), "--rho", "0", "--out", str(tmp_path / "e.npz")],
         "--rho: must be > 0"),
        (["ship", "import", str(tmp_path / "x.csv"), "--roll-damping", "0.1", "--out",
          str(tmp_path / "f.npz")], "--roll-damping: an RAO CSV states its particulars"),
    ]:
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and says in err[0], err


@pytest.mark.slow
def test_a_landing_a_monte_carlo_and_an_envelope_fly_on_an_imported_ship(tmp_path):
    import json

    ship = tmp_path / "ship.npz"
    assert main(["ship", "import", str(SPEED), "--roll-damping", "0.05", "--out",
                 str(ship)]) == 0
    on_it = ["--set", f"ship.response={ship}", "--set", "ship.speed=4", "--set",
             "ship.spot=[-12,0,1.5]"]
    assert main(["land", "ship_landing_ss4", "--set", "weather.sea_state=3", "--out",
                 str(tmp_path / "land")] + on_it) == 0
    rep = json.loads((tmp_path / "land" / "touchdown.json").read_text())
    assert rep["first_contact_time"] is not None
    assert main(["montecarlo", "ship_landing_ss4", "--n", "2", "--workers", "1", "--set",
                 "weather.sea_state=3", "--out", str(tmp_path / "mc")] + on_it) == 0
    assert main(["envelope", "ship_landing_envelope", "--speeds", "10", "--directions", "0",
                 "--n", "1", "--workers", "1", "--sea-states", "3", "--out",
                 str(tmp_path / "env")] + on_it) == 0
    # the ship sails faster than its data go: refused before the run
    assert main(["land", "ship_landing_ss4", "--set", f"ship.response={ship}"]) == 2
    # and on a replayed recording (ship.motion): a Monte Carlo and an envelope
    assert main(["montecarlo", "ship_landing_replay", "--n", "2", "--workers", "1", "--out",
                 str(tmp_path / "mc_replay")]) == 0
    assert main(["envelope", "ship_landing_replay", "--speeds", "10", "--directions", "0",
                 "--n", "1", "--workers", "1", "--set", "wind.sea_level=-26.3", "--out",
                 str(tmp_path / "env_replay")]) == 0
