"""Regenerate a hull's hydrodynamic database (models/frigate_hydro.npz, or the Wigley I model of
Journee's experiments for the validation) with Capytaine's BEM solver.

    pip install 'mjlander[hydro]'                 # Capytaine: needed by this script only
    python scripts/ship_raos.py                   # models/frigate_hydro.npz (see --help)
    python scripts/ship_raos.py --hull wigley1    # tests/data/wigley1_hydro.npz

What it solves (zero forward speed, infinite depth, 3D potential flow): the radiation problems
of the six rigid degrees of freedom on a grid of frequencies (added mass, radiation damping and
the potential on every panel), the diffraction problems at the table's wave frequencies and
headings, and the Froude-Krylov forces. The forward speed is put in afterwards, by
mjlander.world.ship.hydrodynamics (the encounter frequency; Salvesen, Tuck & Faltinsen's speed
terms): for every speed, wave frequency and heading the diffraction force is the Haskind
integral of the radiation potentials at the *encounter* frequency against the incident wave's
normal velocity at the *wave* frequency (the zero-speed free-surface condition at the encounter
frequency, the approximation of strip theory and of Capytaine's own forward_speed),

    F_j^D(omega, beta, U) = -rho sum_faces phi_j(omega_e) (v_0(omega, beta) . n) area

(phi_j for a unit motion amplitude, Capytaine's e^(-i omega t); n out of the hull), and the
Froude-Krylov force is the zero-speed one at the wave frequency (in the ship's frame the incident
pressure rho (i omega_e + U d/dx) phi_0 = i omega rho phi_0). Why not Capytaine's forward-speed
problems directly: their encounter frequency differs for every (wave frequency, heading, speed),
so each needs its own influence matrices and a potential gradient (20 s a point for this mesh on
one core: some 14 h for the table, against a budget of 20 min); at a few points they are solved
anyway and stored (check_*) for the tests to compare with. The solving is the library's
(mjlander.world.ship.hull_build.build_database, which `mjlander ship build` calls); this script
holds the two hulls, their meshes and Wigley I's extra peer.

The frigate: a Wigley hull (y = B/2 (1 - (2x/L)^2) (1 - (z/T)^2)) at frigate size, L = 130 m,
B = 16 m, T = 5 m (1280 panels: under lambda / 8 up to 2.45 rad/s; a lid on the inner free
surface against irregular frequencies); mass the displaced water's; KG for GM = 1.2 m; radii of
gyration 0.38 B (roll), 0.25 L (pitch, yaw), typical of frigates. Wigley I (Journee 1992, Delft
report 909): L = 3 m, B = 0.3 m, T = 0.1875 m, fresh water, the form with alpha = 1, KG 0.0175 m
below the waterline, pitch radius of gyration 0.25 L.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
G = 9.81
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")

HULLS = {
    # L, B, T m; alpha (Wigley's bilge term); rho kg/m^3; panels along and down one side;
    # what sets G: the GM m or KG below the waterline m; radii of gyration (fractions of B, L, L)
    "frigate": dict(L=130.0, B=16.0, T=5.0, alpha=0.0, rho=1025.0, nx=80, nz=8, gm=1.2,
                    gyration=(0.38, 0.25, 0.25), out=ROOT / "models" / "frigate_hydro.npz",
                    omega=np.round(np.arange(0.10, 2.5001, 0.025), 6),
                    radiation_omega=np.round(np.arange(0.05, 2.5001, 0.025), 6),
                    headings_deg=np.arange(0.0, 180.01, 15.0),
                    speeds=np.arange(0.0, 20.01, 2.5),
                    check=((0.6, 180.0, 10.0), (0.5, 135.0, 15.0), (0.6, 45.0, 10.0))),
    # Journee's model: lambda / L from 0.5 to 3 in head seas at Fn 0.2, 0.3, 0.4
    "wigley1": dict(L=3.0, B=0.3, T=0.1875, alpha=1.0, rho=1000.0, nx=60, nz=8, zg=-0.0175,
                    gyration=(0.35, 0.25, 0.25), out=ROOT / "tests" / "data" / "wigley1_hydro.npz",
                    omega=np.round(np.sqrt(2 * math.pi * G / (3.0 * np.linspace(3.0, 0.5, 26))), 6),
                    radiation_omega=np.round(np.arange(1.5, 16.01, 0.1), 6),
                    headings_deg=np.array([180.0]),
                    speeds=np.round(np.array([0.2, 0.3, 0.4]) * math.sqrt(G * 3.0), 6),
                    check=((4.2, 180.0, 1.627),)),
}


def wigley_mesh(L, B, T, alpha, nx, nz):
    """Both sides of a Wigley hull, 2y/B = (1 - zeta^2)(1 - xi^2)(1 + 0.2 xi^2) + alpha zeta^2
    (1 - zeta^8)(1 - xi^2)^4 (xi = 2x/L, zeta = z/T; alpha = 0 and without the 0.2 xi^2 term:
    the frigate's plain form), quadrilaterals with normals out of the hull."""
    import capytaine as cpt

    xs = np.linspace(-L / 2, L / 2, nx + 1)
    zs = -T * (1 - np.cos(np.linspace(0, math.pi / 2, nz + 1)))[::-1]   # finer at the surface
    if alpha == 0.0:
        zs = np.linspace(-T, 0.0, nz + 1)

    def y(x, z):
        xi, ze = 2 * x / L, z / T
        if alpha == 0.0:
            return B / 2 * (1 - xi**2) * (1 - ze**2)
        return B / 2 * ((1 - ze**2) * (1 - xi**2) * (1 + 0.2 * xi**2)
                        + alpha * ze**2 * (1 - ze**8) * (1 - xi**2) ** 4)

    verts, faces, idx = [], [], {}
    for side in (1, -1):
        for i, x in enumerate(xs):
            for j, z in enumerate(zs):
                idx[side, i, j] = len(verts)
                verts.append((x, side * y(x, z), z))
        for i in range(nx):
            for j in range(nz):
                a, b = idx[side, i, j], idx[side, i + 1, j]
                c, d = idx[side, i + 1, j + 1], idx[side, i, j + 1]
                faces.append((a, d, c, b) if side == 1 else (a, b, c, d))
    return cpt.Mesh(vertices=np.array(verts), faces=np.array(faces), name="wigley")


def main() -> None:
    import capytaine as cpt

    from mjlander.world.ship.hull_build import build_database, haskind_error, hull_body

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hull", choices=sorted(HULLS), default="frigate")
    ap.add_argument("--out", default=None)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    h = HULLS[args.hull]
    out = Path(args.out) if args.out else h["out"]
    rho = h["rho"]
    t0 = time.perf_counter()
    mesh = wigley_mesh(h["L"], h["B"], h["T"], h["alpha"], h["nx"], h["nz"])
    kr = h["gyration"]
    hull = dict(rho=rho, g=G, gyration=(kr[0] * h["B"], kr[1] * h["L"], kr[2] * h["L"]),
                name=args.hull, dimensions=(h["L"], h["B"], h["T"]),
                **({"gm": h["gm"]} if "gm" in h else {"zg": h["zg"]}),
                # the lid the shipped databases were solved with (Capytaine's default panels):
                # the frigate's keeps an irregular frequency at 2.35 rad/s (heave added mass
                # 17e6 kg for 4.6e6 around it), above the waves' range but met at speed in head
                # seas; `mjlander ship build` lids finer (hull_build.hull_body). Regenerating
                # the frigate with it changes every sea-state result: left for its own issue
                fine_lid=False)
    hb = hull_body(mesh, **hull)
    wr, w = h["radiation_omega"], h["omega"]
    print(f"{args.hull}: {mesh.nb_faces} panels, displacement {hb.mass:.4g} kg, GM {hb.gm:.3f} "
          f"m, {len(wr)} radiation frequencies, {len(w)} x {len(h['headings_deg'])} "
          "diffraction", flush=True)

    def progress(stage, done, total):
        if stage != "Haskind" or done == total:
            print(f"  {stage}: {done} / {total} ({time.perf_counter() - t0:.0f} s)", flush=True)

    db = build_database(mesh, omega=w, radiation_omega=wr, headings_deg=h["headings_deg"],
                        speeds=h["speeds"], checks=h["check"], jobs=args.jobs,
                        progress=progress, **hull)
    err = haskind_error(db)
    if not np.isnan(err):
        print(f"  Haskind against direct diffraction at zero speed: {100 * err:.2f} % of the "
              "largest force", flush=True)
    # the Wigley sections' own midship coefficient is rao.ikeda_hull's default: the file as
    # before
    db.pop("midship")
    extra = {}
    if args.hull == "wigley1":
        extra = _capytaine_heave_pitch(cpt, hb.body, cpt.BEMSolver(), w, h["speeds"], rho,
                                       hb.inertia, hb.stiffness)
        print(f"  Capytaine's forward speed, heave and pitch: {time.perf_counter() - t0:.0f} s",
              flush=True)

    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(out, **db, **extra)
    print(f"wrote {out} in {time.perf_counter() - t0:.0f} s")


def _capytaine_heave_pitch(cpt, body, solver, w, speeds, rho, inertia, stiffness):
    """Capytaine's own forward-speed heave and pitch RAOs in head seas (the peer result the
    validation sets beside ours): (ns, nw, 2) complex, e^(-i omega_e t)."""
    hp = body.with_only_dofs(["Heave", "Pitch"])
    idx = [2, 4]
    m, c = inertia[np.ix_(idx, idx)], stiffness[np.ix_(idx, idx)]
    rao = np.zeros((len(speeds), len(w), 2), complex)
    for s, u in enumerate(speeds):
        for a, wa in enumerate(w):
            pbs = [cpt.RadiationProblem(body=hp, radiating_dof=d, omega=wa, wave_direction=math.pi,
                                        forward_speed=u, rho=rho, g=G) for d in ("Heave", "Pitch")]
            pbs.append(cpt.DiffractionProblem(body=hp, omega=wa, wave_direction=math.pi,
                                              forward_speed=u, rho=rho, g=G))
            rs = solver.solve_all(pbs, progress_bar=False)
            we = rs[0].problem.encounter_omega
            z = np.array([[rs[j].forces[d] for j in range(2)] for d in ("Heave", "Pitch")])
            fkf = cpt.bem.airy_waves.froude_krylov_force(rs[2].problem)
            f = np.array([rs[2].forces[d] + fkf[d] for d in ("Heave", "Pitch")])
            rao[s, a] = np.linalg.solve(-we**2 * m + c - z, f)
    return {"capytaine_forward_speed_heave_pitch": rao}


if __name__ == "__main__":
    main()
