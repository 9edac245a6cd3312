"""A ship from its hull (mjlander.world.ship.hull_build, `mjlander ship build`): the parametric
form has the block and midship coefficients asked for and is the frigate's Wigley mesh at
p = q = 2; panels meet Capytaine's lambda/8 rule; a database built from a small hull loads as
HullData and ShipResponse, with the hydrostatics of the form's own integrals, the long-wave
limits of the physics, the roll resonance at the natural period, the Haskind diffraction equal
to the direct one and the forward speed within the frigate's tolerances of Capytaine's own;
a user's mesh (STL, gmsh, WAMIT .gdf whole and half) loads with the parametric hull's volume;
bad files and particulars are one line."""

import logging
import math
import sys
from pathlib import Path

import capytaine as cpt
import meshio
import numpy as np
import pytest

from mjlander.app.cli import main
from mjlander.config import ConfigError
from mjlander.world.ship import hull_build as hb
from mjlander.world.ship.hydrodynamics import HullData, wave_force
from mjlander.world.ship.rao import ShipResponse, ikeda_hull

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
from ship_raos import wigley_mesh  # noqa: E402

G, RHO = 9.81, 1025.0
# the small hull of the database tests: 40 m, Cb 0.5, Cm 0.8 (p = 5/3, q = 4), 288 panels
L, B, T, CB, CM = 40.0, 6.0, 2.5, 0.5, 0.8
GM = 0.6


@pytest.fixture(autouse=True)
def _quiet_capytaine():
    # Capytaine logs a warning per curved (non-planar) quadrilateral mesh
    logging.getLogger("capytaine").setLevel(logging.ERROR)


def _small(**kw):
    return hb.parametric_hull(L, B, T, CB, CM, nx=24, nz=6, **kw)


def _one_line(e):
    msg = str(e.value)
    assert "\n" not in msg and msg
    return msg


# --- the parametric form ---------------------------------------------------------------------

@pytest.mark.parametrize("dims,n", [((130.0, 16.0, 5.0), (80, 8)), ((40.0, 6.0, 2.5), (24, 6))])
def test_the_form_at_p_q_2_is_the_frigates_wigley_mesh(dims, n):
    assert hb.form_exponents(4 / 9, 2 / 3) == (2.0, 2.0)
    ours = hb.parametric_hull(*dims, 4 / 9, 2 / 3, nx=n[0], nz=n[1])
    theirs = wigley_mesh(*dims, 0.0, *n)
    assert np.array_equal(ours.vertices, theirs.vertices)
    assert np.array_equal(np.asarray(ours.faces), np.asarray(theirs.faces))
    # normals out of the hull: the divergence theorem's volume positive in each component,
    # and the port side's panels facing port
    assert min(ours.volumes) > 0
    port = ours.faces_centers[:, 1] > 1e-6
    assert np.all(ours.faces_normals[port, 1] > 0)


def _shoelace_midship(mesh):
    """The section at x = 0 from the mesh's own vertices there: its area over B T."""
    v = mesh.vertices[np.abs(mesh.vertices[:, 0]) < 1e-9]
    ang = np.arctan2(v[:, 2] + 1e-12, v[:, 1])          # round the section, y and z
    y, z = v[np.argsort(ang), 1], v[np.argsort(ang), 2]
    area = 0.5 * abs(np.dot(y, np.roll(z, -1)) - np.dot(z, np.roll(y, -1)))
    return area / (np.ptp(v[:, 1]) * -v[:, 2].min())


@pytest.mark.parametrize("cb,cm", [(4 / 9, 2 / 3), (0.5, 0.8), (0.55, 0.75), (0.6, 0.9)])
def test_the_form_has_the_block_and_midship_coefficients_asked(cb, cm):
    mesh = hb.parametric_hull(L, B, T, cb, cm)            # panels by the default rule
    block = mesh.disp_volume / (L * B * T)               # Capytaine's displaced volume
    midship = _shoelace_midship(mesh)
    assert block == pytest.approx(cb, rel=0.015)
    assert midship == pytest.approx(cm, rel=0.015)
    # the library's own section measure (the plane's cuts through the panels, round by Green's
    # theorem) finds the same largest section
    assert hb.hull_dimensions(mesh)["midship"] == pytest.approx(midship, rel=1e-9)


@pytest.mark.parametrize("length,w", [(40.0, None), (130.0, None), (130.0, 2.45)])
def test_the_panels_meet_capytaines_wavelength_rule(length, w):
    beam, draught = 0.123 * length, 0.0385 * length
    nx, nz = hb.panel_counts(length, beam, draught, 0.5, 0.8, omega_max=w)
    mesh = hb.parametric_hull(length, beam, draught, 0.5, 0.8, nx=nx, nz=nz)
    w = hb.shortest_wave_frequency(length) if w is None else w
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=mesh.generate_lid(z=-0.05 * draught))
    assert body.minimal_computable_wavelength <= 2 * math.pi * G / w**2
    assert nx % 2 == 0 and mesh.nb_faces < 2500


@pytest.mark.parametrize("kw,key", [
    (dict(block=0.85), "block: must be below midship (0.8), got 0.85"),
    (dict(block=0.35), "block: the prismatic coefficient"),
    (dict(midship=1.0), "midship"),
    (dict(midship=0.45, block=0.3), "midship"),
    (dict(length=-40.0), "length: must be positive (m), got -40.0"),
    (dict(beam=0.0), "beam"),
    (dict(draught=float("nan")), "draught"),
    (dict(block="fat"), "block: must be a number"),
    (dict(nx=25), "nx: must be even"),
    (dict(nz=1), "nz"),
])
def test_bad_particulars_are_one_line_naming_the_key(kw, key):
    args = dict(length=L, beam=B, draught=T, block=CB, midship=CM, nx=24, nz=6) | kw
    with pytest.raises(ConfigError) as e:
        hb.parametric_hull(**args)
    assert key in _one_line(e)


# --- a user's mesh ---------------------------------------------------------------------------

def _write_stl(path, vertices, quads):
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    meshio.write(path, meshio.Mesh(vertices, [("triangle", tris)]), file_format="stl")


def _write_gdf(path, vertices, quads, isy=0):
    """WAMIT's geometric data file (WAMIT User Manual, sec. 6.1): a title, ULEN GRAV, ISX ISY,
    NPAN, then each panel's four vertices x y z, counter-clockwise seen from the water."""
    lines = ["mjlander test hull", f"1.0 {G}", f"0 {isy}", str(len(quads))]
    for q in quads:
        lines += [" ".join(f"{c:.15g}" for c in vertices[i]) for i in q]
    Path(path).write_text("\n".join(lines) + "\n")


def test_a_users_mesh_loads_with_the_parametric_hulls_volume(tmp_path):
    mesh = _small()
    v, q = mesh.vertices, np.asarray(mesh.faces)
    ref = mesh.disp_volume
    _write_stl(tmp_path / "hull.stl", v, q)
    meshio.write(tmp_path / "hull.msh", meshio.Mesh(v, [("quad", q)]), file_format="gmsh22",
                 binary=False)
    _write_gdf(tmp_path / "hull.gdf", v, q)
    port = q[np.all(v[q, 1] >= -1e-12, axis=1)]            # the port half, ISY = 1
    _write_gdf(tmp_path / "half.gdf", v, port, isy=1)
    for name, rel in (("hull.stl", 2e-3), ("hull.msh", 1e-9), ("hull.gdf", 1e-9),
                      ("half.gdf", 1e-9)):
        h = hb.load_hull(tmp_path / name)
        assert h.volume == pytest.approx(ref, rel=rel), name   # the STL's split quads: 0.08 %
        assert (h.length, h.beam, h.draught) == pytest.approx((L, B, T), rel=1e-9), name
        assert h.midship == pytest.approx(CM, rel=0.015), name
    # the hull the loaded mesh makes floats as the parametric one does
    a = hb.hull_body(hb.load_hull(tmp_path / "hull.gdf").mesh, gm=GM, gyration=(2, 10, 10))
    b = hb.hull_body(mesh, gm=GM, gyration=(2, 10, 10))
    assert a.stiffness == pytest.approx(b.stiffness, rel=1e-9, abs=1e-6 * b.stiffness.max())
    assert a.mass == pytest.approx(b.mass, rel=1e-9)


def test_a_hull_out_of_the_water_keeps_its_immersed_part(tmp_path):
    # lifted by half its draught: what is under z = 0 is the form's lower half, whose volume is
    # L B T p/(p+1) times the integral of 1 - s^q over s from 1/2 to 1
    mesh = hb.parametric_hull(L, B, T, CB, CM, nx=24, nz=12).translated_z(T / 2)
    _write_gdf(tmp_path / "lifted.gdf", mesh.vertices, np.asarray(mesh.faces))
    h = hb.load_hull(tmp_path / "lifted.gdf")
    p, q = hb.form_exponents(CB, CM)
    exact = L * B * T * p / (p + 1) * (0.5 - (1 - 0.5 ** (q + 1)) / (q + 1))
    assert h.draught == pytest.approx(T / 2, rel=1e-9)
    assert h.volume == pytest.approx(exact, rel=0.015)
    assert h.mesh.vertices[:, 2].max() <= 1e-9
    # handed to the database whole, the hull floats on the same immersed part
    assert hb.hull_body(mesh, gm=GM, gyration=(2, 10, 10)).mass == \
        pytest.approx(RHO * h.volume, rel=1e-9)


def test_bad_mesh_files_are_one_line(tmp_path):
    mesh = _small()
    v, q = mesh.vertices, np.asarray(mesh.faces)
    (tmp_path / "garbage.stl").write_text("hello world\nnot a mesh\n")
    (tmp_path / "garbage.gdf").write_text("hello world\nnot a mesh\n")
    (tmp_path / "hull.xyz").write_text("1 2 3\n")
    _write_gdf(tmp_path / "above.gdf", v + [0, 0, T + 1], q)
    _write_stl(tmp_path / "inside_out.stl", v, q[:, ::-1])
    lop = v.copy()
    lop[lop[:, 1] < 0, 1] *= 0.8                        # the starboard side 20 % leaner
    _write_gdf(tmp_path / "asymmetric.gdf", lop, q)
    _write_gdf(tmp_path / "offset.gdf", v + [0, 0.1, 0], q)
    port = q[np.all(v[q, 1] >= -1e-12, axis=1)]
    _write_stl(tmp_path / "half.stl", v, port)           # a half with no symmetry flag
    c = mesh.faces_centers
    hole = (c[:, 1] > 0) & (np.abs(c[:, 0]) < 8) & (c[:, 2] < -0.5)
    _write_gdf(tmp_path / "holed.gdf", v, q[~hole])
    for name, want in (("missing.stl", "no such mesh file"),
                       ("garbage.stl", "not a readable stl mesh"),
                       ("garbage.gdf", "not a readable gdf mesh"),
                       ("hull.xyz", "unknown mesh format"),
                       ("above.gdf", "no panels below the waterline"),
                       ("inside_out.stl", "normals point into the hull"),
                       ("asymmetric.gdf", "not port-starboard symmetric"),
                       ("offset.gdf", "not port-starboard symmetric"),
                       ("half.stl", "only one side of the hull"),
                       ("holed.gdf", "not closed below the waterline")):
        with pytest.raises(ConfigError) as e:
            hb.load_hull(tmp_path / name)
        msg = _one_line(e)
        assert want in msg and name in msg, (name, msg)


# --- Ikeda's hull from the database ----------------------------------------------------------

def test_ikeda_reads_the_midship_coefficient_and_its_sections_bilge():
    info = dict(HullData().info)                         # the frigate's: no midship
    assert "midship" not in info
    old = ikeda_hull(info)
    t, b, zg = info["draught"], info["beam"], info["kg"] - info["draught"]
    z = -t * t / b                                       # Wigley's 45-degree point
    assert old.midship == 2.0 / 3.0
    assert old.keel_radius == math.hypot(b / 2 * (1 - (z / t) ** 2), z - zg)
    # given the Wigley section's own coefficient, the general section is the same hull
    same = ikeda_hull(info | {"midship": 2.0 / 3.0})
    assert same.keel_radius == pytest.approx(old.keel_radius, rel=1e-12)
    # a fuller section (Cm 0.8, q = 4): the keels where the section's slope is 45 degrees,
    # found here numerically on y = B/2 (1 - (-z/T)^4)
    full = ikeda_hull(info | {"midship": 0.8})
    zs = np.linspace(-t, 0.0, 200001)
    slope = np.abs(np.gradient(b / 2 * (1 - (-zs / t) ** 4), zs))
    k = int(np.argmin(np.abs(slope - 1.0)))
    ys = b / 2 * (1 - (-zs[k] / t) ** 4)
    assert full.midship == 0.8
    assert full.keel_radius == pytest.approx(math.hypot(ys, zs[k] - zg), rel=1e-4)


# --- a database built from the small hull ----------------------------------------------------

OMEGA = [0.4, 0.8, 0.9, 1.0, 1.1, 1.5]                   # rad/s; 0.4: a 385 m wave, 10 L
CHECK = (0.8, 180.0, 4.0)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    calls = []
    db = hb.build_database(
        _small(), rho=RHO, g=G, gm=GM, gyration=(0.38 * B, 0.25 * L, 0.25 * L), omega=OMEGA,
        radiation_omega=np.round(np.arange(0.3, 2.51, 0.2), 6), headings_deg=[0, 90, 180],
        speeds=[0.0, 4.0], checks=(CHECK,), progress=lambda *a: calls.append(a), name="small")
    path = tmp_path_factory.mktemp("hull") / "small_hydro.npz"
    np.savez(path, **db)
    return db, path, calls


@pytest.mark.slow
def test_the_built_database_loads_and_has_the_forms_hydrostatics(built):
    db, path, calls = built
    hull = HullData(path)
    assert hull.info["midship"] == pytest.approx(CM, rel=0.015)
    assert hull.info["hull"] == "small"
    # progress: every problem reported, the count rising to the total
    solved = [c for c in calls if c[0] == "radiation and diffraction"]
    assert solved[-1][1] == solved[-1][2] == len(db["radiation_omega"]) * 6 + len(OMEGA) * 3
    assert solved[0][1] == 0 and np.all(np.diff([c[1] for c in solved]) > 0)
    assert [c[1] for c in calls if c[0] == "forward-speed checks"] == [1]
    p, q = hb.form_exponents(CB, CM)
    c = hull.hydrostatic_stiffness
    # heave: rho g times the waterplane's area L B p/(p+1) (the integral of 2 y at z = 0)
    assert c[2, 2] == pytest.approx(RHO * G * L * B * p / (p + 1), rel=0.01)
    # the displacement: rho Cb L B T, within the mesh's chords
    assert hull.info["mass"] == pytest.approx(RHO * CB * L * B * T, rel=0.015)
    assert hull.info["mass"] == pytest.approx(RHO * hull.info["volume"], rel=1e-12)
    # roll: C44 = rho g (I_T + V (z_B - z_G)), the waterplane's inertia I_T the integral of
    # (2/3) y^3 dx, (2/3) (B/2)^3 L (1 - 3/(p+1) + 3/(2p+1) - 1/(3p+1)); Capytaine's I_T takes
    # y^2 at each panel's centre, 2 % low on this coarse mesh (0.5 % at twice the panels)
    it = 2 / 3 * (B / 2) ** 3 * L * (1 - 3 / (p + 1) + 3 / (2 * p + 1) - 1 / (3 * p + 1))
    zb, zg = hull.info["kb"] - T, hull.info["kg"] - T
    assert c[3, 3] / (RHO * G) - hull.info["volume"] * (zb - zg) == pytest.approx(it, rel=0.025)
    assert hull.info["gm"] == pytest.approx(GM, rel=1e-9)
    m = hull.mass_matrix
    assert np.diag(m)[3:] == pytest.approx(hull.info["mass"] * np.array(
        [0.38 * B, 0.25 * L, 0.25 * L]) ** 2, rel=1e-12)


@pytest.mark.slow
def test_the_built_ship_follows_long_waves_and_rolls_at_its_natural_period(built):
    _, path, _ = built
    r = ShipResponse(hull=path)
    head, beam = 2, 1
    k = OMEGA[0] ** 2 / G
    assert abs(r.transfer["heave"][0, 0, head]) == pytest.approx(1.0, abs=0.03)
    assert abs(r.transfer["pitch"][0, 0, head]) == pytest.approx(k, rel=0.05)
    for d in ("sway", "roll", "yaw"):                   # symmetric: nothing lateral head on
        assert np.abs(r.transfer[d][:, :, [0, head]]).max() < \
            1e-6 * np.abs(r.transfer[d]).max()
    wr = r.omega[np.argmax(np.abs(r.transfer["roll"][0, :, beam]))]
    assert 2 * math.pi / wr == pytest.approx(r.natural_roll_period(), rel=0.06)
    # Ikeda's hull is the database's: its Cm, not the Wigley section's 2/3
    assert ikeda_hull(r.info).midship == pytest.approx(CM, rel=0.015)


@pytest.mark.slow
def test_the_haskind_diffraction_is_the_direct_one_at_rest_and_speed_is_capytaines(built):
    db, path, _ = built
    err = hb.haskind_error(db)
    assert err < 0.03
    # at 4 m/s in head seas: the wave force within the frigate's 15 % of Capytaine's own
    # forward-speed problem (tests/test_hydrodynamics.py)
    hull = HullData(path)
    f = wave_force(hull)[1, OMEGA.index(CHECK[0]), 2]
    ref = db["check_excitation"][0]
    for i in (2, 4):
        assert abs(f[i] - ref[i]) <= 0.15 * abs(ref[i])
    # and speed changes the force (the encounter frequency): the table is not the zero-speed
    assert np.abs(db["diffraction"][1] - db["diffraction"][0]).max() > \
        0.05 * np.abs(db["diffraction"][0]).max()


def test_bad_database_arguments_are_one_line():
    mesh = _small()
    base = dict(gm=GM, gyration=(2.0, 10.0, 10.0), omega=[0.5], radiation_omega=[0.4, 0.6],
                headings_deg=[0, 90, 180], speeds=[0.0])
    for kw, key in ((dict(gm=None), "gm, kg"), (dict(kg=2.0), "gm, kg"),
                    (dict(gm=-0.1), "gm: must be positive"),
                    (dict(gyration=(2.0, 10.0)), "gyration"),
                    (dict(omega=[0.5, 0.4]), "omega"),
                    (dict(radiation_omega=[0.4]), "radiation_omega"),
                    (dict(headings_deg=[0, 45, 180]), "headings_deg"),
                    (dict(speeds=[-1.0, 0.0]), "speeds")):
        with pytest.raises(ConfigError) as e:
            hb.build_database(mesh, **(base | kw))
        assert key in _one_line(e), kw


# --- the command ---------------------------------------------------------------------------

COARSE = ["--speeds", "0,4", "--max-frequency", "2.5", "--frequency-step", "0.1",
          "--heading-step", "45"]


@pytest.mark.parametrize("argv, says", [
    (["--mesh", "h.stl", "--length", "40", "--gm", "1"], "--length: a mesh gives the hull's"),
    (["--length", "40", "--beam", "6", "--draught", "2.5", "--gm", "1"],
     "--block: the parametric hull needs"),
    (["--length", "40", "--beam", "6", "--draught", "2.5", "--block", "0.5"],
     "--gm, --kg: give one"),
    (["--length", "40", "--beam", "6", "--draught", "2.5", "--block", "0.5", "--gm", "1",
      "--heading-step", "50"], "--heading-step: must divide 180 deg, got 50.0"),
    (["--length", "40", "--beam", "6", "--draught", "2.5", "--block", "0.9", "--gm", "1"],
     "block: must be below midship (0.8), got 0.9"),
    (["--mesh", "nosuch.stl", "--gm", "1"], "nosuch.stl"),
    (["--length", "40", "--beam", "6", "--draught", "2.5", "--block", "0.5", "--gm", "1",
      "--speeds", "0,four"], "--speeds: expected numbers separated by commas (m/s)"),
])
def test_the_build_command_refuses_what_it_cannot_build_in_one_line(tmp_path, capsys, argv,
                                                                     says, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["ship", "build", *argv, "--out", "x.npz"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert not (tmp_path / "x.npz").exists()


@pytest.mark.slow
def test_the_build_command_writes_a_ship_from_particulars_or_a_mesh(tmp_path, capsys):
    # the parametric hull, then the same hull as a user's STL: the same ship, give or take the
    # STL's triangles (0.08 % of the volume)
    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    assert main(["ship", "build", "--length", str(L), "--beam", str(B), "--draught", str(T),
                 "--block", str(CB), "--gm", str(GM), *COARSE, "--out", str(a)]) == 0
    said = capsys.readouterr().out
    assert "radiation and diffraction: 0 / " in said and "natural roll period" in said
    ra = ShipResponse(a)
    mesh = hb.parametric_hull(L, B, T, CB, CM, omega_max=2.5)
    _write_stl(tmp_path / "hull.stl", mesh.vertices, np.asarray(mesh.faces))
    assert main(["ship", "build", "--mesh", str(tmp_path / "hull.stl"), "--gm", str(GM),
                 *COARSE, "--out", str(b)]) == 0
    rb = ShipResponse(b)
    assert ra.info["gm"] == pytest.approx(GM, rel=1e-9) == rb.info["gm"]
    assert rb.info["mass"] == pytest.approx(ra.info["mass"], rel=2e-3)
    assert rb.natural_roll_period() == pytest.approx(ra.natural_roll_period(), rel=0.02)
    beam = int(np.argmin(np.abs(ra.heading - math.pi / 2)))
    peak = np.abs(ra.transfer["roll"][0, :, beam]).max()
    assert np.abs(rb.transfer["roll"][0, :, beam]).max() == pytest.approx(peak, rel=0.05)
    # the database is what a scenario flies: a landing, a Monte Carlo and an envelope on it
    on_it = ["--set", f"ship.response={a}", "--set", "ship.speed=4", "--set",
             "ship.spot=[-12,0,1.5]"]
    assert main(["land", "ship_landing_ss4", "--set", "weather.sea_state=3", "--out",
                 str(tmp_path / "land")] + on_it) == 0
    assert main(["montecarlo", "ship_landing_ss4", "--n", "2", "--workers", "1", "--set",
                 "weather.sea_state=3", "--out", str(tmp_path / "mc")] + on_it) == 0
    assert main(["envelope", "ship_landing_envelope", "--speeds", "10", "--directions", "0",
                 "--n", "1", "--workers", "1", "--sea-states", "3", "--out",
                 str(tmp_path / "env")] + on_it) == 0
    # it sails no faster than it was solved for
    capsys.readouterr()
    assert main(["land", "ship_landing_ss4", "--set", f"ship.response={a}", "--set",
                 "ship.speed=8", "--out", str(tmp_path / "fast")]) == 2
    assert "tabulated up to 4 m/s, got 8" in capsys.readouterr().err


@pytest.mark.slow
def test_the_fine_lid_takes_out_the_irregular_frequencies_capytaines_default_leaves():
    # the interior free-surface problem of the hull's section resonates (the irregular
    # frequencies of the BEM, John 1950), first in heave near omega^2 = g k coth(k T),
    # k = 2 pi / B: 3.2 rad/s for this hull, met in head seas at speed; a lid with Capytaine's
    # default panels leaves a jump of the heave added mass there, ours (half the hull's panels)
    # a smooth curve from 2.5 to 4.5 rad/s
    from capytaine import BEMSolver, RadiationProblem

    mesh = hb.parametric_hull(L, B, T, CB, CM, omega_max=2.5)
    ws = np.round(np.arange(2.5, 4.51, 0.1), 6)
    jumps = {}
    for fine in (False, True):
        body = hb.hull_body(mesh, gm=GM, gyration=(0.38 * B, 0.25 * L, 0.25 * L),
                            fine_lid=fine).body
        res = BEMSolver().solve_all([RadiationProblem(body=body, radiating_dof="Heave", omega=w)
                                     for w in ws], progress_bar=False)
        a = np.array([r.added_masses["Heave"] for r in res])
        jumps[fine] = np.abs(np.diff(a)).max() / np.abs(a).mean()
    assert jumps[True] < 0.03 < 0.15 < jumps[False], jumps
