"""A ship's hydrodynamic database from its hull (`mjlander ship build`): a parametric hull from
its particulars or a user's mesh, solved with Capytaine's BEM (Ancellin & Dias 2019, "Capytaine:
a Python-based linear potential flow solver", J. Open Source Softw. 4(36), 1341) into the arrays
mjlander.world.ship.hydrodynamics.HullData reads (scripts/ship_raos.py builds the frigate's
models/frigate_hydro.npz with it).

The parametric hull (our generalisation of Wigley's form; Wigley 1934, "A comparison of
experiment and calculated wave-profiles and wave-resistances for a form having parabolic
waterlines", Proc. R. Soc. A 144, 144-159; the frigate's is its p = q = 2 case):

    y = B/2 (1 - |xi|^p) (1 - |zeta|^q),   xi = 2x/L in [-1, 1], zeta = z/T in [-1, 0],

whose midship section has the area coefficient Cm = q/(q+1), its waterplane the area
L B p/(p+1), and whose displaced volume is Cb L B T with the block coefficient
Cb = (p/(p+1)) (q/(q+1)): q = Cm/(1-Cm) and p = Cp/(1-Cp) with Cp = Cb/Cm the prismatic
coefficient. p, q > 1 (Cm and Cp above 0.5) keep the sides wall-sided at the waterline and the
waterlines smooth at midship.

A user's mesh (load_hull), read by Capytaine's own loader (cpt.load_mesh): WAMIT .gdf, NEMOH
.mar, HAMS .pnl, HydroStar .hst, and through meshio .stl, .msh (gmsh), .obj, .ply, .off, .vtk,
.vtu (FORMATS). Its convention, the database's: metres, x forward, y to port, z up, the calm
waterline at z = 0, panels' normals out of the hull into the water; the part below z = 0 is kept
(the lid of the inner free surface is added, against irregular frequencies).

What is solved (zero forward speed, infinite depth; the forward speed is put in afterwards by
mjlander.world.ship.hydrodynamics, Salvesen, Tuck & Faltinsen's speed terms): the radiation
problems of the six rigid degrees of freedom on a frequency grid, keeping each panel's
potential; the diffraction problems directly at the wave frequencies and headings (zero speed);
for every speed, wave frequency and heading the diffraction force as the Haskind integral of the
radiation potentials at the encounter frequency against the incident wave's normal velocity at
the wave frequency,

    F_j^D(omega, beta, U) = -rho sum_faces phi_j(omega_e) (v_0(omega, beta) . n) area,

the Froude-Krylov force at the wave frequency, and at a few check points Capytaine's own
forward-speed problems (the peer the database's speed terms are compared with).

Panels: Capytaine's resolution rule, every panel's radius (centre to farthest vertex) under
lambda/8 of the shortest wave solved, lambda = 2 pi g / omega_max^2 (its solve_all warns
beyond it); panel_counts sizes the parametric hull to it. The frigate's 80 x 8 panels a side
over 130 m meet it up to 2.45 rad/s.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mjlander.config import ConfigError

G = 9.81                 # m/s^2, the project's (hydrodynamics.encounter_frequency's)
RHO_SEA = 1025.0         # kg/m^3
CPT_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")   # Capytaine's rigid-body dofs

# our choice of default midship-section coefficient: a frigate's is about 0.75-0.82
MIDSHIP = 0.8
# our choice of the shortest wave a default parametric mesh resolves: a tenth of the hull's
# length (the frigate's responses to waves under 10 m, L/13, are below 4 % of their peaks)
SHORTEST_WAVE_FRACTION = 0.1
# our tolerances for a hull the half-heading database can stand for (its other side the
# mirror): the centre of buoyancy within 0.5 % of the beam of the centreline (a heel of about
# 1 degree moves it that far for a frigate's section), the half-breadths within 2 %
SYMMETRY_BUOYANCY = 0.005
SYMMETRY_EXTENT = 0.02
# the immersed mesh's volume from its x, y and z components must agree within this fraction:
# beyond it the mesh is not closed below the waterline or its normals are mixed (our choice)
CLOSURE = 0.02

# what load_hull reads: extension -> the format name Capytaine's loader takes (meshio's own name
# for the meshio formats: Capytaine 3.0 hands ".msh" to meshio as "msh", which meshio refuses)
FORMATS = {".gdf": "gdf", ".mar": "nemoh", ".nemoh": "nemoh", ".pnl": "pnl", ".hst": "hst",
           ".stl": "stl", ".msh": "gmsh", ".obj": "obj", ".ply": "ply", ".off": "off",
           ".vtk": "vtk", ".vtu": "vtu"}


def _capytaine():
    try:
        import capytaine as cpt
    except ImportError:
        raise ConfigError("building a hull's database needs Capytaine: "
                          "pip install 'mjlander[hydro]'") from None
    return cpt


def _number(key: str, value, unit: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{key}: must be a number ({unit}), got {value!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise ConfigError(f"{key}: must be positive ({unit}), got {value!r}")
    return v


# --- the parametric hull ---------------------------------------------------------------------


def form_exponents(block: float, midship: float = MIDSHIP) -> tuple[float, float]:
    """(p, q) of the parametric form for the block and midship-section coefficients: q =
    Cm/(1-Cm), p = Cp/(1-Cp) with Cp = Cb/Cm (module docstring). Refused (ConfigError): a
    midship coefficient outside (0.5, 1), a block coefficient not below it or a prismatic
    coefficient Cb/Cm not above 0.5."""
    cm = _number("midship", midship, "midship-section coefficient, 0.5-1")
    cb = _number("block", block, "block coefficient")
    if not 0.5 < cm < 1.0:
        raise ConfigError(f"midship: must be in (0.5, 1) (the section's area over beam x "
                          f"draught; a frigate's is about 0.75-0.82), got {midship!r}")
    if cb >= cm:
        raise ConfigError(f"block: must be below midship ({cm:g}), got {block!r}")
    if cb / cm <= 0.5:
        raise ConfigError(f"block: the prismatic coefficient block / midship must be above 0.5 "
                          f"(a smooth waterline at midship), got {block!r} / {cm:g} = "
                          f"{cb / cm:.3g}")
    cp = cb / cm
    return _whole(cp / (1 - cp)), _whole(cm / (1 - cm))


def _whole(x: float) -> float:
    """x, or the whole number within 1e-12 of it (4/9 and 2/3 give Wigley's p = q = 2 exactly,
    not 2 - 2e-16: the frigate's mesh to the bit)."""
    r = round(x)
    return float(r) if abs(x - r) <= 1e-12 * max(1.0, abs(x)) else x


def shortest_wave_frequency(length: float) -> float:
    """rad/s: the frequency of the deep-water wave SHORTEST_WAVE_FRACTION of length m long, the
    default highest frequency a parametric mesh resolves."""
    return math.sqrt(2 * math.pi * G / (SHORTEST_WAVE_FRACTION * length))


def _section_levels(q: float, draught: float, nz: int) -> np.ndarray:
    """z m of the nz + 1 waterlines from the keel (-T) to the surface (0): uniform for q <= 2
    (the frigate's Wigley form), for a fuller section crowded towards the bilge as
    1 + z/T = u^e, u uniform, e = min(q/2, 2) (our choice: it keeps the panels' girths within a
    factor of about 5 of each other up to Cm = 0.9)."""
    e = min(max(q / 2.0, 1.0), 2.0)
    if e < 1.0 + 1e-9:
        return np.linspace(-draught, 0.0, nz + 1)
    return -draught * (1.0 - np.linspace(0.0, 1.0, nz + 1) ** e)


def _grid(length, beam, draught, p, q, nx, nz):
    """The vertices (both sides) and quadrilaterals of the parametric hull, normals out of it
    (the vertex order of scripts/ship_raos.py's wigley_mesh)."""
    xs = np.linspace(-length / 2, length / 2, nx + 1)
    zs = _section_levels(q, draught, nz)
    xx, zz = np.meshgrid(xs, zs, indexing="ij")                 # (nx + 1, nz + 1)
    half = beam / 2 * (1 - np.abs(2 * xx / length) ** p) * (1 - np.abs(zz / draught) ** q)
    verts = []
    faces = []
    n = (nx + 1) * (nz + 1)
    for s, side in enumerate((1, -1)):
        verts.append(np.stack([xx, side * half, zz], -1).reshape(-1, 3))
        i, j = np.meshgrid(np.arange(nx), np.arange(nz), indexing="ij")
        a = s * n + i * (nz + 1) + j
        b, c, d = a + (nz + 1), a + (nz + 1) + 1, a + 1
        quad = np.stack([a, d, c, b] if side == 1 else [a, b, c, d], -1).reshape(-1, 4)
        faces.append(quad)
    return np.concatenate(verts), np.concatenate(faces)


def _panel_extents(verts, faces):
    """Each quadrilateral's radius m (centre of its vertices to the farthest one)."""
    v = verts[faces]                                             # (n, 4, 3)
    centre = v.mean(axis=1, keepdims=True)
    return np.linalg.norm(v - centre, axis=-1).max(axis=1)


def panel_counts(length: float, beam: float, draught: float, block: float,
                 midship: float = MIDSHIP, omega_max: float | None = None) -> tuple[int, int]:
    """(nx, nz): panels along and down each side of the parametric hull (nx even, nx >= 8,
    nz >= 4) whose every panel's radius is under lambda/8 at omega_max rad/s (Capytaine's
    rule; default shortest_wave_frequency(length), waves a tenth of the hull's length: 800-1400
    panels, about 2 s a frequency on two cores): from square panels of that radius, the
    largest panel's longer side refined (nx by 2 or nz by 1) until all are under it."""
    p, q = form_exponents(block, midship)
    length = _number("length", length, "m")
    beam = _number("beam", beam, "m")
    draught = _number("draught", draught, "m")
    w = shortest_wave_frequency(length) if omega_max is None else \
        _number("omega_max", omega_max, "rad/s")
    limit = 2 * math.pi * G / w**2 / 8
    h = limit * math.sqrt(2.0)                   # the side of a square panel of that radius
    girth = draught + beam / 2                   # the midship section's, near enough to start
    nx = max(8, 2 * math.ceil(length / h / 2))
    nz = max(4, math.ceil(girth / h))
    for _ in range(200):
        verts, faces = _grid(length, beam, draught, p, q, nx, nz)
        r = _panel_extents(verts, faces)
        if r.max() <= limit:
            return nx, nz
        worst = faces[int(np.argmax(r))]
        v = verts[worst]
        along = np.ptp(v[:, 0])
        down = np.linalg.norm(v[:, 1:].max(axis=0) - v[:, 1:].min(axis=0))
        if along >= down:
            nx += 2
        else:
            nz += 1
    raise ConfigError(f"omega_max: {w:g} rad/s needs more than {nx} x {nz} panels a side "
                      f"for a {length:g} m hull")


def parametric_hull(length: float, beam: float, draught: float, block: float,
                    midship: float = MIDSHIP, nx: int | None = None, nz: int | None = None,
                    omega_max: float | None = None, name: str = "parametric"):
    """The parametric hull (module docstring) of length, beam and draught m and the block and
    midship-section coefficients, both sides, as a capytaine Mesh with normals out of the hull:
    nx panels along and nz down each side (default panel_counts at omega_max rad/s). With
    block 4/9 and midship 2/3 (p = q = 2) it is scripts/ship_raos.py's plain Wigley mesh."""
    cpt = _capytaine()
    length = _number("length", length, "m")
    beam = _number("beam", beam, "m")
    draught = _number("draught", draught, "m")
    p, q = form_exponents(block, midship)
    if nx is None or nz is None:
        cx, cz = panel_counts(length, beam, draught, block, midship, omega_max)
        nx = cx if nx is None else nx
        nz = cz if nz is None else nz
    for key, v, low in (("nx", nx, 4), ("nz", nz, 2)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
            raise ConfigError(f"{key}: must be a whole number of panels >= {low}, got {v!r}")
    if nx % 2:
        raise ConfigError(f"nx: must be even (a row of vertices at midship), got {nx}")
    verts, faces = _grid(length, beam, draught, p, q, int(nx), int(nz))
    return cpt.Mesh(vertices=verts, faces=faces, name=name)


# --- a user's hull ---------------------------------------------------------------------------


@dataclass(frozen=True)
class HullMesh:
    """A hull's immersed mesh (a capytaine Mesh, below z = 0) and its particulars from it:
    length, beam, draught m (the immersed part's extents), midship (its largest section's area
    over beam x draught), volume m^3 (displaced) and the file it came from."""

    mesh: object
    length: float
    beam: float
    draught: float
    midship: float
    volume: float
    source: str = ""


def section_area(mesh, x: float) -> float:
    """m^2: the area of the immersed mesh's section by the plane at x, by Green's theorem round
    the section's boundary, 1/2 |sum (y_a z_b - y_b z_a)| over the segments the plane cuts
    from the panels (each oriented along n x e_x, n the panel's outward normal, so that they
    run one way round; the boundary's closing segment on z = 0 adds nothing)."""
    v = mesh.vertices
    f = np.asarray(mesh.faces)                     # (n, 4), triangles' last vertex repeated
    s = v[f, 0] - x                                # (n, 4)
    pts = []
    for i in range(4):
        a, b = f[:, i], f[:, (i + 1) % 4]
        sa, sb = s[:, i], s[:, (i + 1) % 4]
        cut = (sa < 0) != (sb < 0)
        t = np.where(cut, sa / np.where(cut, sa - sb, 1.0), 0.0)
        pts.append((cut, v[a] + t[:, None] * (v[b] - v[a])))
    cuts = np.stack([c for c, _ in pts], axis=1)   # (n, 4)
    total = 0.0
    normals = mesh.faces_normals
    for k in np.nonzero(cuts.any(axis=1))[0]:
        ps = [pts[i][1][k] for i in range(4) if cuts[k, i]]
        d = np.array([0.0, normals[k, 2], -normals[k, 1]])      # n x e_x
        for p0, p1 in zip(ps[0::2], ps[1::2]):
            if np.dot(p1 - p0, d) < 0:
                p0, p1 = p1, p0
            total += 0.5 * (p0[1] * p1[2] - p1[1] * p0[2])
    return abs(total)


def hull_dimensions(mesh) -> dict:
    """length, beam, draught m of the mesh's immersed part (its extents), its displaced volume
    m^3 and its midship-section coefficient: the largest section's area over beam x draught,
    sought at 9 stations over the middle 40 % of the length (our choice)."""
    wet = mesh.immersed_part()
    v = wet.vertices
    length = float(np.ptp(v[:, 0]))
    beam = float(np.ptp(v[:, 1]))
    draught = float(-v[:, 2].min())
    x0 = float(v[:, 0].min())
    area = max(section_area(wet, x0 + f * length) for f in np.linspace(0.3, 0.7, 9))
    return dict(length=length, beam=beam, draught=draught, volume=float(wet.volume),
                midship=area / (beam * draught))


def load_hull(path: str | Path, file_format: str | None = None) -> HullMesh:
    """The immersed part of the hull in the mesh file path (format from its extension, or
    file_format: one of Capytaine's names, e.g. "gdf", "stl", "nemoh"), checked, with its
    particulars (HullMesh). Convention: metres, x forward, y to port, z up, the waterline at
    z = 0, normals out of the hull. A file Capytaine cannot read, or a mesh with no panels
    below the waterline, with its normals into the hull, open below the waterline, not
    piercing the waterline, or not port-starboard symmetric: a one-line ConfigError."""
    cpt = _capytaine()
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such mesh file")
    fmt = file_format or FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise ConfigError(f"{path}: unknown mesh format '{path.suffix}' (read: "
                          f"{', '.join(sorted(FORMATS))})")
    try:
        with warnings.catch_warnings():
            # meshio's test for a binary STL overflows on an ASCII one's first bytes: harmless
            warnings.simplefilter("ignore", RuntimeWarning)
            mesh = cpt.load_mesh(path, file_format=fmt)
        mesh = mesh.merged()                 # a half mesh with a symmetry flag: both sides
    except Exception as e:                   # each reader has its own errors
        first = (str(e).strip().splitlines() or [type(e).__name__])[0]
        raise ConfigError(f"{path}: not a readable {fmt} mesh ({first})") from None
    if mesh.nb_faces == 0 or not np.all(np.isfinite(mesh.vertices)):
        raise ConfigError(f"{path}: the mesh has no panels")
    wet = mesh.immersed_part()
    if wet.nb_faces == 0:
        z = mesh.vertices[:, 2]
        raise ConfigError(f"{path}: no panels below the waterline z = 0 (the mesh spans z = "
                          f"{z.min():g} to {z.max():g} m; z up, waterline at 0, metres)")
    vols = np.asarray(wet.volumes, float)
    if np.all(vols < 0):
        raise ConfigError(f"{path}: the panels' normals point into the hull (displaced volume "
                          f"{float(np.mean(vols)):.4g} m^3); reverse their vertex order")
    if vols.min() <= 0 or np.ptp(vols) > CLOSURE * vols.mean():
        raise ConfigError(f"{path}: the mesh is not closed below the waterline or its normals "
                          "are mixed (displaced volume from its x, y, z components: "
                          + ", ".join(f"{x:.4g}" for x in vols) + " m^3)")
    dims = hull_dimensions(wet)
    length, beam = dims["length"], dims["beam"]
    if wet.waterplane_area <= 1e-6 * length * beam:
        raise ConfigError(f"{path}: the hull does not pierce the waterline z = 0 (no "
                          "waterplane: nothing holds it up in heave)")
    if beam > length:
        raise ConfigError(f"{path}: the hull is wider ({beam:g} m in y) than long ({length:g} "
                          "m in x): x must point forward, y to port")
    ymin, ymax = float(wet.vertices[:, 1].min()), float(wet.vertices[:, 1].max())
    if min(-ymin, ymax) <= 1e-6 * beam:
        raise ConfigError(f"{path}: only one side of the hull (y from {ymin:.4g} to {ymax:.4g} "
                          "m): mesh both sides, or give the half as a WAMIT .gdf with ISY = 1")
    yb = float(np.asarray(wet.center_of_buoyancy)[1])
    if abs(ymax + ymin) > SYMMETRY_EXTENT * beam or abs(yb) > SYMMETRY_BUOYANCY * beam:
        raise ConfigError(f"{path}: the hull is not port-starboard symmetric (half-breadths "
                          f"{ymax:.4g} and {-ymin:.4g} m, centre of buoyancy y = {yb:.3g} m, "
                          f"{100 * abs(yb) / beam:.2g} % of the beam; allowed "
                          f"{100 * SYMMETRY_BUOYANCY:g} %): the database's other side is the "
                          "mirror")
    return HullMesh(mesh=wet, length=length, beam=beam, draught=dims["draught"],
                    midship=dims["midship"], volume=dims["volume"], source=str(path))


# --- the database ----------------------------------------------------------------------------


@dataclass
class HullBody:
    """A hull ready for Capytaine (hull_body): its FloatingBody (the six rigid dofs about the
    centre of gravity, the inner free surface's lid), mesh, particulars (SI) and its mass
    matrix and hydrostatic stiffness about G (6, 6)."""

    body: object
    mesh: object
    name: str
    length: float
    beam: float
    draught: float
    midship: float
    volume: float
    mass: float
    zg: float                 # m, G above the waterline
    kg: float                 # m, G above the keel
    kb: float                 # m, the centre of buoyancy above the keel
    gm: float                 # m, C44 / (rho g V)
    inertia: np.ndarray
    stiffness: np.ndarray


def hull_body(mesh, *, rho: float = RHO_SEA, g: float = G, gm: float | None = None,
              kg: float | None = None, zg: float | None = None,
              gyration: Sequence[float], name: str = "hull",
              dimensions: Sequence[float] | None = None, midship: float | None = None,
              fine_lid: bool = True) -> HullBody:
    """The hull of mesh (both sides, normals out; its part below z = 0 is the wetted hull) as a
    HullBody, floating at its displacement (mass rho V kg): G on the centreline at the height
    that gives the metacentric height gm m, or kg m above the keel, or zg m above the waterline
    (exactly one); the roll, pitch and yaw radii of gyration gyration m (kxx, kyy, kzz: the
    inertia's diagonal m k^2, the rest the solid hull's). dimensions (length, beam, draught m)
    and midship default to the mesh's (hull_dimensions). fine_lid False: Capytaine's default
    lid (the shipped frigate's database was solved with it; scripts/ship_raos.py keeps it)."""
    cpt = _capytaine()
    known = None
    if isinstance(mesh, HullMesh):             # load_hull measured it already
        known = dict(length=mesh.length, beam=mesh.beam, draught=mesh.draught,
                     volume=mesh.volume, midship=mesh.midship)
        mesh = mesh.mesh
    rho = _number("rho", rho, "kg/m^3")
    g = _number("g", g, "m/s^2")
    if sum(x is not None for x in (gm, kg, zg)) != 1:
        raise ConfigError("gm, kg: give exactly one of the metacentric height gm (m) and the "
                          f"centre of gravity's height kg (m above the keel), got gm={gm!r}, "
                          f"kg={kg!r}, zg={zg!r}")
    if len(gyration) != 3:
        raise ConfigError(f"gyration: must be the roll, pitch and yaw radii of gyration (3 "
                          f"values, m), got {gyration!r}")
    kr = [_number(k, v, "m") for k, v in zip(("gyration roll", "gyration pitch",
                                              "gyration yaw"), gyration)]
    if mesh.vertices[:, 2].max() > 0.0:
        mesh = mesh.immersed_part()                 # the wetted hull: what is under z = 0
    if mesh.nb_faces == 0:
        raise ConfigError("mesh: no panels below the waterline z = 0")
    dims = known if known is not None else hull_dimensions(mesh)
    if dimensions is not None:
        dims["length"], dims["beam"], dims["draught"] = (float(x) for x in dimensions)
    if midship is not None:
        dims["midship"] = float(midship)
    t = dims["draught"]
    volume = float(mesh.disp_volume)
    if not volume > 0:
        raise ConfigError(f"mesh: the displaced volume must be positive (normals out of the "
                          f"hull), got {volume:.4g} m^3")
    mass = rho * volume
    kb = t + float(np.asarray(mesh.center_of_buoyancy)[2])
    if gm is not None:
        gm = float(gm)
        if not math.isfinite(gm) or gm <= 0:
            raise ConfigError(f"gm: must be positive (m, a stable hull), got {gm!r}")
        body0 = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)),
                                 center_of_mass=(0, 0, 0), mass=mass)
        zg = float(body0.transversal_metacentric_height) - gm
    elif kg is not None:
        kg = float(kg)
        if not math.isfinite(kg):
            raise ConfigError(f"kg: must be a finite number (m above the keel), got {kg!r}")
        zg = kg - t
    else:
        zg = float(zg)
    cog = (0.0, 0.0, zg)
    # the lid of the inner free surface, against irregular frequencies: Capytaine's own lid
    # (its default panels) leaves them in (the 130 m frigates' heave added mass jumps to -9.4e6
    # kg at 2.10 rad/s, the shipped database's to 17e6 at 2.35), panels of half the hull's
    # largest take them out over the mesh's range (measured; the lid's panels are our choice)
    radius = None if not fine_lid else 0.5 * float(np.max(np.linalg.norm(
        mesh.vertices[mesh.faces] - mesh.faces_centers[:, None, :], axis=2)))
    lid = mesh.generate_lid(z=-0.05 * t, faces_max_radius=radius)
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                            lid_mesh=lid, center_of_mass=cog, mass=mass, name=name)
    stiffness = body.compute_hydrostatic_stiffness(rho=rho, g=g).values
    inertia = body.compute_rigid_body_inertia(rho=rho).values
    for j, k in zip((3, 4, 5), kr):
        inertia[j, j] = mass * k**2                  # radii of gyration, not a solid hull
    return HullBody(body=body, mesh=mesh, name=name, length=dims["length"], beam=dims["beam"],
                    draught=t, midship=dims["midship"], volume=volume, mass=mass, zg=zg,
                    kg=kg if kg is not None else t + zg, kb=kb,
                    gm=float(stiffness[3, 3] / (rho * g * volume)), inertia=inertia,
                    stiffness=stiffness)


def _increasing(key: str, v, unit: str, lo: float = 0.0, strict_lo: bool = True) -> np.ndarray:
    a = np.atleast_1d(np.asarray(v, float))
    if a.ndim != 1 or len(a) == 0 or not np.all(np.isfinite(a)):
        raise ConfigError(f"{key}: must be a list of numbers ({unit}), got {v!r}")
    if (a[0] <= lo if strict_lo else a[0] < lo) or np.any(np.diff(a) <= 0):
        raise ConfigError(f"{key}: must be {'positive' if strict_lo else 'non-negative'} and "
                          f"strictly increasing ({unit}), got {v!r}")
    return a


def build_database(mesh, *, rho: float = RHO_SEA, g: float = G, gm: float | None = None,
                   kg: float | None = None, zg: float | None = None,
                   gyration: Sequence[float], omega, radiation_omega, headings_deg, speeds,
                   checks: Sequence[Sequence[float]] = (), jobs: int = 1,
                   progress: Callable[[str, int, int], None] | None = None,
                   name: str = "hull", dimensions: Sequence[float] | None = None,
                   midship: float | None = None, fine_lid: bool = True) -> dict:
    """The hydrodynamic database of the hull of mesh (a capytaine Mesh, both sides, normals out:
    parametric_hull's, or load_hull's HullMesh), as the dict of arrays np.savez writes and
    HullData reads: zero-speed radiation at radiation_omega rad/s, the wave forces at the wave
    frequencies omega rad/s, headings headings_deg deg (0 following, 180 head seas: uniform over
    0-180 for HullData) and speeds m/s (the Haskind diffraction at each speed's encounter
    frequency; radiation_omega should span those), with the direct zero-speed diffraction
    (diffraction_direct) and at the checks (wave frequency rad/s, heading deg, speed m/s)
    Capytaine's own forward-speed problems. The hull's mass, G and inertia: hull_body (rho
    kg/m^3, g m/s^2, gm / kg / zg m, gyration m, dimensions, midship, fine_lid). jobs: Capytaine's
    parallel processes (joblib). progress(stage, done, total), if given, is called as the
    problems are solved (stage "radiation and diffraction", "Haskind", "forward-speed checks").
    Besides HullData's keys the dict holds midship, the section coefficient Ikeda's roll
    damping reads (rao.ikeda_hull)."""
    cpt = _capytaine()
    from capytaine.bem.airy_waves import airy_waves_velocity, froude_krylov_force

    wr = _increasing("radiation_omega", radiation_omega, "rad/s")
    w = _increasing("omega", omega, "rad/s")
    headings = _increasing("headings_deg", headings_deg, "deg", lo=0.0, strict_lo=False)
    if len(headings) > 1 and (headings[0] != 0.0 or abs(headings[-1] - 180.0) > 1e-9 or
                              not np.allclose(np.diff(headings), headings[1] - headings[0])):
        raise ConfigError(f"headings_deg: must be uniform over 0-180 deg (0 following, 180 head "
                          f"seas; the other side is the mirror), got {headings_deg!r}")
    if headings[-1] > 180.0:
        raise ConfigError(f"headings_deg: must be within 0-180 deg (the other side is the "
                          f"mirror), got {headings_deg!r}")
    speeds = _increasing("speeds", speeds, "m/s", lo=0.0, strict_lo=False)
    if len(wr) < 2:
        raise ConfigError(f"radiation_omega: needs at least two frequencies (rad/s), got "
                          f"{radiation_omega!r}")
    jobs = int(jobs)
    if jobs < 1:
        raise ConfigError(f"jobs: must be at least 1 (processes), got {jobs}")
    hb = hull_body(mesh, rho=rho, g=g, gm=gm, kg=kg, zg=zg, gyration=gyration, name=name,
                   dimensions=dimensions, midship=midship, fine_lid=fine_lid)
    rho, g, body, mesh = float(rho), float(g), hb.body, hb.mesh
    betas = np.radians(headings)
    solver = cpt.BEMSolver()

    # radiation at every grid frequency, with the potential on the hull, and the diffraction
    # directly at zero speed (the check of the Haskind integral) at the wave frequencies, in
    # groups by frequency so that both share each influence matrix
    groups = []
    for x in wr:
        pbs = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=x, rho=rho, g=g)
               for d in CPT_DOFS]
        if np.any(np.isclose(w, x)):
            pbs += [cpt.DiffractionProblem(body=body, wave_direction=b, omega=x, rho=rho, g=g)
                    for b in betas]
        groups.append(pbs)
    for x in w[~np.isin(np.round(w, 6), np.round(wr, 6))]:
        groups.append([cpt.DiffractionProblem(body=body, wave_direction=b, omega=x, rho=rho,
                                              g=g) for b in betas])
    total = sum(len(p) for p in groups)
    # solved a few frequencies at a time so that progress can be reported between them (each
    # problem's result is its own: the same as one batch)
    per = max(4 * jobs, math.ceil(len(groups) / 20))
    res, done = [], 0
    if progress is not None:
        progress("radiation and diffraction", 0, total)
    for k in range(0, len(groups), per):
        batch = [p for grp in groups[k:k + per] for p in grp]
        res += solver.solve_all(batch, n_jobs=jobs, keep_details=True, progress_bar=False)
        done += len(batch)
        if progress is not None:
            progress("radiation and diffraction", done, total)
    nr, nf = len(wr), mesh.nb_faces
    added, damping = np.zeros((nr, 6, 6)), np.zeros((nr, 6, 6))
    psi = np.zeros((nr, 6, nf), complex)       # potential of a unit *velocity*, on the hull
    direct = np.zeros((len(w), len(betas), 6), complex)
    fk = np.zeros_like(direct)
    for r in res:
        if isinstance(r.problem, cpt.RadiationProblem):
            i, j = int(np.argmin(np.abs(wr - r.omega))), CPT_DOFS.index(r.radiating_dof)
            for k, d in enumerate(CPT_DOFS):
                added[i, k, j] = r.added_masses[d]
                damping[i, k, j] = r.radiation_dampings[d]
            psi[i, j] = r.potential[body.hull_mask] / (-1j * r.omega)
        else:
            i = int(np.argmin(np.abs(w - r.omega)))
            j = int(np.argmin(np.abs(betas - r.wave_direction)))
            direct[i, j] = [r.forces[d] for d in CPT_DOFS]
            fkf = froude_krylov_force(r.problem)
            fk[i, j] = [fkf[d] for d in CPT_DOFS]

    # the Haskind diffraction at each speed's encounter frequency
    centres, normals, areas = mesh.faces_centers, mesh.faces_normals, mesh.faces_areas
    haskind = np.zeros((len(speeds), len(w), len(betas), 6), complex)
    for a, wa in enumerate(w):
        for b, beta in enumerate(betas):
            pb = cpt.DiffractionProblem(body=body, wave_direction=beta, omega=wa, rho=rho, g=g)
            vn = np.sum(airy_waves_velocity(centres, pb) * normals, axis=1) * areas
            for s, u in enumerate(speeds):
                we = wa - wa**2 / g * u * math.cos(beta)
                p = _interp_psi(wr, psi, abs(we))
                if we < 0:
                    p = np.conj(p)
                haskind[s, a, b] = -rho * (-1j * we) * (p @ vn)
        if progress is not None:
            progress("Haskind", a + 1, len(w))

    # Capytaine's own forward-speed problems at a few points (the tests' peer reference)
    checks = np.array(checks, float).reshape(-1, 3) if len(checks) else np.array(checks, float)
    c_a, c_b = np.zeros((len(checks), 6, 6)), np.zeros((len(checks), 6, 6))
    c_f, c_we = np.zeros((len(checks), 6), complex), np.zeros(len(checks))
    for m, (wa, bdeg, u) in enumerate(checks):
        beta = math.radians(bdeg)
        pbs = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=wa, wave_direction=beta,
                                    forward_speed=u, rho=rho, g=g) for d in CPT_DOFS]
        pbs.append(cpt.DiffractionProblem(body=body, omega=wa, wave_direction=beta,
                                          forward_speed=u, rho=rho, g=g))
        rs = solver.solve_all(pbs, n_jobs=jobs, progress_bar=False)
        for r in rs[:6]:
            j = CPT_DOFS.index(r.radiating_dof)
            for k, d in enumerate(CPT_DOFS):
                c_a[m, k, j] = r.added_masses[d]
                c_b[m, k, j] = r.radiation_dampings[d]
        fkf = froude_krylov_force(rs[-1].problem)
        c_f[m] = [rs[-1].forces[d] + fkf[d] for d in CPT_DOFS]
        c_we[m] = rs[-1].problem.encounter_omega * np.sign(wa - wa**2 / g * u * math.cos(beta))
        if progress is not None:
            progress("forward-speed checks", m + 1, len(checks))

    out = dict(hull=name, length=hb.length, beam=hb.beam, draught=hb.draught, rho=rho, g=g,
               mass=hb.mass, volume=hb.volume, gm=hb.gm, kg=hb.kg, kb=hb.kb, panels=nf,
               mass_matrix=hb.inertia, hydrostatic_stiffness=hb.stiffness,
               radiation_omega=wr, added_mass=added, radiation_damping=damping,
               omega=w, heading=betas, speed=speeds, froude_krylov=fk, diffraction=haskind,
               diffraction_direct=direct, check_points=checks, check_encounter_omega=c_we,
               check_added_mass=c_a, check_radiation_damping=c_b, check_excitation=c_f,
               midship=hb.midship)
    return {k: np.asarray(v) for k, v in out.items()}


def haskind_error(db: dict) -> float:
    """The Haskind diffraction at zero speed against the direct one, as a fraction of the
    largest direct force (the database's own check; NaN without a zero speed)."""
    speeds = np.asarray(db["speed"])
    s0 = int(np.argmin(np.abs(speeds)))
    if abs(speeds[s0]) > 1e-9:
        return math.nan
    direct = db["diffraction_direct"]
    return float(np.abs(db["diffraction"][s0] - direct).max() / np.abs(direct).max())


def _interp_psi(grid, psi, x):
    """psi (n, 6, nf) linearly at x on grid (held at its ends)."""
    i = int(np.clip(np.searchsorted(grid, x) - 1, 0, len(grid) - 2))
    f = float(np.clip((x - grid[i]) / (grid[i + 1] - grid[i]), 0.0, 1.0))
    return (1 - f) * psi[i] + f * psi[i + 1]
