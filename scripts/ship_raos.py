"""Regenerate the ship's response table (models/frigate_rao.npz) with Capytaine's BEM solver.

    pip install 'mjlander[hydro]'        # Capytaine: needed by this script only
    python scripts/ship_raos.py          # writes models/frigate_rao.npz (about 2 min on 2 cores)

The hull: a Wigley hull (y = B/2 (1 - (2x/L)^2) (1 - (z/T)^2)), the parametric form BEM codes are
checked on, at frigate size: L = 130 m, B = 16 m, draught T = 5 m (1280 panels: under lambda / 8 up
to 2.45 rad/s; a lid on the inner free surface against irregular frequencies). Mass: the displaced
water's; the centre of gravity KG above the keel so that GM = GM_TARGET; radii of gyration 0.38 B
(roll) and 0.25 L (pitch, yaw), typical of frigates. Capytaine solves radiation (six rigid dofs)
and diffraction at each frequency and heading; the RAOs follow from the equation of motion with a
roll viscous damping added: potential flow gives only the wave-making roll damping (0.06 % of
critical for this hull at zero speed: printed, and stored as roll_wave_damping), so alone it would
amplify roll at resonance some 1 / (2 x 0.0006) = 800 times over the quasi-static response; bilge
keels, hull friction and eddy making bring a frigate's total roll damping to about 10 % of critical
(ITTC 7.5-02-07-04.5; Himeno 1981), so ROLL_DAMPING = 0.10 of critical is added at the natural roll
frequency.

The table (zero forward speed; the simulator applies the encounter frequency): RAO amplitude
(heave m/m, roll and pitch rad/m) and phase (rad, of the motion relative to the wave crest at the
centre of motion) against wave frequency (rad/s) and heading beta (rad, the waves' direction of
travel relative to the bow: 0 following, pi head seas), plus the hydrostatics and the natural
roll period.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

L, B, T = 130.0, 16.0, 5.0      # m
GM_TARGET = 1.2                 # m, transverse metacentric height (frigates: 1-1.5 m)
ROLL_DAMPING = 0.10             # fraction of critical, added (viscous)
RHO, G = 1025.0, 9.81
OMEGAS = np.round(np.arange(0.10, 2.5001, 0.025), 6)   # rad/s (2.5: waves of 9.9 m)
HEADINGS = np.radians(np.arange(0.0, 181.0, 22.5))  # 0 following .. 180 head seas


def wigley_mesh(nx: int, nz: int):
    import capytaine as cpt

    xs = np.linspace(-L / 2, L / 2, nx + 1)
    zs = np.linspace(-T, 0.0, nz + 1)

    def y(x, z):
        return B / 2 * (1 - (2 * x / L) ** 2) * (1 - (z / T) ** 2)

    verts, faces = [], []
    idx = {}
    for side in (1, -1):
        for i, x in enumerate(xs):
            for j, z in enumerate(zs):
                idx[side, i, j] = len(verts)
                verts.append((x, side * y(x, z), z))
        for i in range(nx):
            for j in range(nz):
                a, b = idx[side, i, j], idx[side, i + 1, j]
                c, d = idx[side, i + 1, j + 1], idx[side, i, j + 1]
                faces.append((a, d, c, b) if side == 1 else (a, b, c, d))   # normals out
    return cpt.Mesh(vertices=np.array(verts), faces=np.array(faces), name="wigley")


def main() -> None:
    import capytaine as cpt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "models" /
                                         "frigate_rao.npz"))
    ap.add_argument("--nx", type=int, default=80)
    ap.add_argument("--nz", type=int, default=8)
    args = ap.parse_args()
    t0 = time.perf_counter()
    mesh = wigley_mesh(args.nx, args.nz)
    volume = float(mesh.disp_volume)
    mass = RHO * volume
    kb = T + float(np.asarray(mesh.center_of_buoyancy)[2])   # above the keel
    body0 = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)),
                             center_of_mass=(0, 0, 0), mass=mass)
    gm0 = float(body0.transversal_metacentric_height)     # with G at the waterline
    zg = gm0 - GM_TARGET                                  # G below the waterline by -zg
    cog = (0.0, 0.0, zg)
    # a lid on the inner free surface removes the irregular frequencies of the hull's interior
    lid = mesh.generate_lid(z=-0.05 * T)
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                            lid_mesh=lid, center_of_mass=cog, mass=mass, name="frigate")
    stiffness = body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    inertia = body.compute_rigid_body_inertia(rho=RHO)
    gy = {"Roll": 0.38 * B, "Pitch": 0.25 * L, "Yaw": 0.25 * L}
    for dof, k in gy.items():                            # radii of gyration, not a solid hull
        inertia.loc[dof, dof] = mass * k**2
    problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, rho=RHO, g=G)
                for w in OMEGAS for d in body.dofs]
    problems += [cpt.DiffractionProblem(body=body, wave_direction=beta, omega=w, rho=RHO, g=G)
                 for w in OMEGAS for beta in HEADINGS]
    results = cpt.BEMSolver().solve_all(problems, progress_bar=False)
    ds = cpt.assemble_dataset(results)
    ds["inertia_matrix"] = inertia
    ds["hydrostatic_stiffness"] = stiffness
    c44 = float(stiffness.sel(influenced_dof="Roll", radiating_dof="Roll"))
    i44 = float(inertia.sel(influenced_dof="Roll", radiating_dof="Roll"))
    a44 = ds["added_mass"].sel(radiating_dof="Roll", influenced_dof="Roll")
    # the natural roll frequency with the added mass there (fixed point over the table)
    wn = math.sqrt(c44 / i44)
    for _ in range(20):
        wn = math.sqrt(c44 / (i44 + float(a44.interp(omega=wn))))
    critical = 2 * math.sqrt(c44 * (i44 + float(a44.interp(omega=wn))))
    b44 = ROLL_DAMPING * critical
    wave_damping = float(ds["radiation_damping"].sel(radiating_dof="Roll", influenced_dof="Roll")
                         .interp(omega=wn)) / critical   # potential flow's own, of critical
    dissipation = 0.0 * ds["hydrostatic_stiffness"]
    dissipation.loc[{"influenced_dof": "Roll", "radiating_dof": "Roll"}] = b44
    rao = cpt.post_pro.rao(ds, dissipation=dissipation)   # (omega, wave_direction, dof)
    out = {}
    for dof in ("Heave", "Roll", "Pitch"):
        r = rao.sel(radiating_dof=dof).transpose("omega", "wave_direction").values
        out[f"{dof.lower()}_amplitude"] = np.abs(r)
        out[f"{dof.lower()}_phase"] = np.angle(r)
    np.savez(args.out, omega=OMEGAS, heading=HEADINGS, length=L, beam=B, draught=T,
             mass=mass, volume=volume, gm=GM_TARGET, kg=T + zg, kb=kb, c44=c44, i44=i44,
             a44_at_natural=float(a44.interp(omega=wn)), roll_natural_period=2 * math.pi / wn,
             roll_damping=ROLL_DAMPING, roll_wave_damping=wave_damping,
             panels=mesh.nb_faces, **out)
    print(f"wrote {args.out}: {mesh.nb_faces} panels, {len(OMEGAS)} frequencies x "
          f"{len(HEADINGS)} headings in {time.perf_counter() - t0:.0f} s; displacement "
          f"{mass / 1e3:.0f} t, GM {GM_TARGET} m, natural roll period {2 * math.pi / wn:.2f} s, "
          f"roll damping from potential flow {100 * wave_damping:.2f} % of critical (added: "
          f"{100 * ROLL_DAMPING:.0f} %)")


if __name__ == "__main__":
    main()
