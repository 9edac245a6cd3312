"""``mjlander ship import``: a user's ship data (a Capytaine dataset, WAMIT output, a BEMIO .h5,
an RAO CSV) into the simulator's response table (mjlander.world.ship.response_table); ``mjlander
ship build``: a ship's hydrodynamic database from its hull, a mesh or its particulars, solved by
Capytaine (mjlander.world.ship.hull_build). A scenario names either as ``ship.response:
SHIP.npz`` (docs/own_ship.md)."""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path

import numpy as np

from mjlander.app.outputs import Outputs
from mjlander.config import ConfigError

EXIT_OK = 0


def _format(path: Path, given: str | None) -> str:
    if given:
        return given
    suffix = path.suffix.lower()
    if suffix in (".nc", ".nc4"):
        return "capytaine"
    if suffix == ".csv":
        return "csv"
    if suffix in (".h5", ".hdf5"):
        return "bemio"
    if suffix in (".1", ".3", ".hst", ".4") or Path(str(path) + ".1").is_file():
        return "wamit"
    raise ConfigError(f"{path}: cannot tell its format from its name; give --format "
                      "capytaine, wamit, bemio or csv")


def _fraction(value, key: str):
    if value is None:
        raise ConfigError(f"{key}: BEM data have no viscous roll damping; give it as a "
                          "fraction of critical (a frigate's is 0.05-0.10 at speed)")
    if not (math.isfinite(value) and 0 <= value < 1):
        raise ConfigError(f"{key}: must be in [0, 1), got {value!r}")
    return value


def cmd_ship_import(args) -> int:
    from mjlander.world.ship import response_table as rt

    path = Path(args.file)
    fmt = _format(path, args.format)
    out = Outputs("ship import", force=args.force).file(args.out, "--out", (".npz",))
    for key, value in (("--rho", args.rho), ("--wamit-length", args.wamit_length)):
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{key}: must be > 0, got {value!r}")
    if fmt == "csv":
        for key, value in (("--roll-damping", args.roll_damping), ("--kg", args.kg),
                           ("--mass-matrix", args.mass_matrix), ("--draught", args.draught)):
            if value is not None:
                raise ConfigError(f"{key}: an RAO CSV states its particulars in its header; "
                                  "this option is for BEM data")
        table = rt.from_rao_csv(path)
    elif fmt == "capytaine":
        table = rt.from_capytaine(path, _fraction(args.roll_damping, "--roll-damping"),
                                  kg=args.kg)
    else:
        what = "WAMIT's .1, .3 and .hst hold" if fmt == "wamit" else "a BEMIO .h5 holds"
        if args.mass_matrix is None or args.draught is None or args.kg is None:
            raise ConfigError(f"--mass-matrix, --draught and --kg: {what} no mass "
                              "properties; give the 6x6 mass matrix (CSV), the draught and "
                              "KG, m")
        try:
            mass = np.loadtxt(args.mass_matrix, delimiter=",", ndmin=2)
        except (OSError, ValueError) as e:
            raise ConfigError(f"--mass-matrix {args.mass_matrix}: not a 6x6 CSV of numbers "
                              f"({str(e).splitlines()[0]})") from None
        damping = _fraction(args.roll_damping, "--roll-damping")
        if args.body < 1:
            raise ConfigError(f"--body: the bodies are counted from 1, got {args.body}")
        if fmt == "bemio":
            table = rt.from_bemio(path, mass, args.draught, args.kg, damping, body=args.body)
        else:
            wamit = (".1", ".3", ".hst", ".4")
            stem = path.with_suffix("") if path.suffix.lower() in wamit else path
            table = rt.from_wamit(stem, mass, args.draught, args.kg, damping, rho=args.rho,
                                  length=args.wamit_length,
                                  motions=path.suffix.lower() == ".4")
    table.save(out)
    t = table.transfer
    print(f"wrote {out}: {len(table.speed)} speeds ({table.speed[0]:g}-{table.speed[-1]:g} "
          f"m/s), {len(table.omega)} frequencies ({table.omega[0]:.3g}-{table.omega[-1]:.3g} "
          f"rad/s), {len(table.heading)} headings over 0-180 deg; natural roll period "
          f"{table.natural_roll_period():.2f} s; peak heave {np.abs(t['heave']).max():.3f} m/m, "
          f"roll {math.degrees(np.abs(t['roll']).max()):.2f} deg/m")
    if table.info.get("note"):
        print(f"  note: {table.info['note']}")
    print(f"  fly it: --set ship.response={out} (ship.spot from its reference point "
          f"{table.info.get('reference_point', 'as the data give it')})")
    return EXIT_OK


def _list(text: str, key: str, unit: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise ConfigError(f"{key}: expected numbers separated by commas ({unit}), got "
                          f"{text!r}") from None


def cmd_ship_build(args) -> int:
    from mjlander.world.ship import hull_build as hb
    from mjlander.world.ship.hydrodynamics import HullData
    from mjlander.world.ship.rao import ShipResponse

    out = Outputs("ship build", force=args.force).file(args.out, "--out", (".npz",))
    particulars = {"--length": args.length, "--beam": args.beam, "--draught": args.draught,
                   "--block": args.block}
    given = [k for k, v in particulars.items() if v is not None]
    if args.mesh is not None and given:
        raise ConfigError(f"{given[0]}: a mesh gives the hull's form; --length, --beam, "
                          "--draught and --block are for the parametric hull")
    if args.mesh is None and len(given) != 4:
        missing = [k for k in particulars if k not in given]
        raise ConfigError(f"{missing[0]}: the parametric hull needs --length, --beam, --draught "
                          "(m) and --block (the block coefficient); or give --mesh HULL")
    if (args.gm is None) == (args.kg is None):
        raise ConfigError("--gm, --kg: give one, the metacentric height (m) or the centre of "
                          "gravity's height above the keel (m)")
    speeds = _list(args.speeds, "--speeds", "m/s")
    if not speeds or speeds[0] != 0 or any(b <= a for a, b in zip(speeds, speeds[1:])):
        raise ConfigError(f"--speeds: must start at 0 and increase (m/s), got {args.speeds!r}")
    for key, v in (("--frequency-step", args.frequency_step), ("--heading-step",
                                                                 args.heading_step)):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(f"{key}: must be > 0, got {v!r}")
    if abs(180.0 / args.heading_step - round(180.0 / args.heading_step)) > 1e-9:
        raise ConfigError(f"--heading-step: must divide 180 deg, got {args.heading_step!r}")
    if args.jobs < 1:
        raise ConfigError(f"--jobs: must be at least 1, got {args.jobs}")
    logging.getLogger("capytaine").setLevel(logging.ERROR)   # its per-mesh notes
    hull = hb.load_hull(args.mesh) if args.mesh is not None else None
    length, beam = (hull.length, hull.beam) if hull is not None else (args.length, args.beam)
    top = args.max_frequency or hb.shortest_wave_frequency(length)
    if not (math.isfinite(top) and top > args.frequency_step):
        raise ConfigError(f"--max-frequency: must be above --frequency-step, got {top!r}")
    if hull is not None:
        mesh, midship = hull, None
        form = f"{args.mesh}: {hull.mesh.nb_faces} panels under the waterline"
    else:
        mesh = hb.parametric_hull(args.length, args.beam, args.draught, args.block,
                                  midship=args.midship, omega_max=top)
        midship = args.midship
        form = (f"parametric hull {args.length:g} x {args.beam:g} x {args.draught:g} m, Cb "
                f"{args.block:g}, Cm {args.midship:g}: {mesh.nb_faces} panels")
    step = args.frequency_step
    omega = np.round(np.arange(2 * step, top + 1e-9, step), 9)
    # the radiation on to the encounter frequency of the shortest wave met head on at the top
    # speed (4 x the step beyond the waves' range): held beyond its grid, the Haskind
    # diffraction of the waves met above it is spurious (a heave of 0.087 m/m for 0.008 at
    # 1.1 rad/s, 10 m/s, for a 130 m frigate whose grid stopped at 2.18 rad/s)
    top_e = top + top ** 2 * max(speeds) / hb.G
    radiation = np.unique(np.round(np.r_[np.arange(step, top + 1e-9, step),
                                         np.arange(top, top_e + 4 * step, 4 * step)], 9))
    headings = np.arange(0.0, 180.0 + 1e-9, args.heading_step)
    gyration = (args.roll_gyration if args.roll_gyration is not None else 0.38 * beam,
                args.pitch_gyration if args.pitch_gyration is not None else 0.25 * length,
                args.yaw_gyration if args.yaw_gyration is not None else 0.25 * length)
    print(f"{form}; {len(radiation)} radiation frequencies to {radiation[-1]:.3g} rad/s, "
          f"{len(omega)} x {len(headings)} wave frequencies x headings, speeds "
          f"{', '.join(f'{u:g}' for u in speeds)} m/s", flush=True)
    t0, shown = time.perf_counter(), {}

    def progress(stage, done, total):
        tenth = int(10 * done / max(total, 1))
        if shown.get(stage) != tenth and (stage != "Haskind" or done == total):
            shown[stage] = tenth
            print(f"  {stage}: {done} / {total} ({time.perf_counter() - t0:.0f} s)",
                  flush=True)

    db = hb.build_database(mesh, rho=args.rho, gm=args.gm, kg=args.kg, gyration=gyration,
                           omega=omega, radiation_omega=radiation, headings_deg=headings,
                           speeds=speeds, jobs=args.jobs, progress=progress, name=out.stem,
                           midship=midship)
    np.savez(out, **db)
    data = HullData(out)                          # the checks a scenario's load makes
    response = ShipResponse(data)
    err = hb.haskind_error(db)
    print(f"wrote {out} in {time.perf_counter() - t0:.0f} s: displacement {db['mass'] / 1e3:.4g} "
          f"t, GM {db['gm']:.3f} m, KG {db['kg']:.3f} m, natural roll period "
          f"{2 * math.pi / data.roll_natural_frequency():.2f} s"
          + ("" if np.isnan(err) else f"; Haskind against direct diffraction {100 * err:.2f} "
             "% of the largest force"))
    print(f"  roll damping (Ikeda, at rest) {response.info['roll_damping'][0].max():.3f} of "
          f"critical; fly it: --set ship.response={out} (ship.spot from the centre of gravity)")
    return EXIT_OK


def add_ship_commands(sub, force) -> None:
    """The parser of ``mjlander ship`` and its subcommands (force: adds --force)."""
    s = sub.add_parser("ship", help="bring your own ship: import its hydrodynamic data, or "
                       "build it from its hull")
    ss = s.add_subparsers(dest="ship_command", required=True, parser_class=type(s))
    i = ss.add_parser("import", help="a Capytaine dataset (.nc), WAMIT output (.1/.3/.hst, or "
                      ".4), a WEC-Sim BEMIO .h5 or an RAO CSV into a response table for "
                      "ship.response")
    i.add_argument("file", metavar="FILE", help="the data: FILE.nc, FILE.h5, FILE.csv, or "
                   "WAMIT's stem or any of its .1, .3, .hst (motions solved here) or its .4 "
                   "(WAMIT's own motions)")
    i.add_argument("--out", required=True, help="the response table to write (.npz)")
    i.add_argument("--format", choices=("capytaine", "wamit", "bemio", "csv"),
                   help="default: from the file's name")
    i.add_argument("--roll-damping", type=float, help="viscous roll damping added to BEM data, "
                   "fraction of critical (Capytaine, WAMIT; with a .4: the damping its run "
                   "had, for the heel in turns)")
    i.add_argument("--mass-matrix", help="WAMIT, BEMIO: the 6x6 mass matrix about the data's "
                   "reference point, CSV (kg, kg m, kg m^2)")
    i.add_argument("--draught", type=float, help="WAMIT, BEMIO: the draught, m")
    i.add_argument("--kg", type=float, help="the centre of gravity above the keel, m (WAMIT; "
                   "Capytaine: default its centre of mass)")
    i.add_argument("--rho", type=float, default=1025.0, help="WAMIT: water density, kg/m^3")
    i.add_argument("--wamit-length", type=float, default=1.0, help="WAMIT: ULEN, m")
    i.add_argument("--body", type=int, default=1, help="BEMIO: which body of the file (1-based)")
    force(i)
    i.set_defaults(func=cmd_ship_import)

    b = ss.add_parser("build", help="a ship's hydrodynamic database from its hull (a mesh or "
                      "its particulars), solved by Capytaine (pip install 'mjlander[hydro]')")
    b.add_argument("--mesh", help="the hull: .stl, .gdf, .msh, .obj, ... (m; x forward, y port, "
                   "z up, the waterline at z = 0; both sides, or a WAMIT .gdf half with ISY 1)")
    b.add_argument("--length", type=float, help="the parametric hull's length, m")
    b.add_argument("--beam", type=float, help="its beam, m")
    b.add_argument("--draught", type=float, help="its draught, m")
    b.add_argument("--block", type=float, help="its block coefficient")
    b.add_argument("--midship", type=float, default=0.8, help="its midship-section coefficient "
                   "(default 0.8, a frigate's)")
    b.add_argument("--gm", type=float, help="the metacentric height, m")
    b.add_argument("--kg", type=float, help="or the centre of gravity above the keel, m")
    b.add_argument("--roll-gyration", type=float, help="the roll radius of gyration, m "
                   "(default 0.38 beam)")
    b.add_argument("--pitch-gyration", type=float, help="m (default 0.25 length)")
    b.add_argument("--yaw-gyration", type=float, help="m (default 0.25 length)")
    b.add_argument("--speeds", default="0,2.5,5,7.5,10", help="the ship's speeds, m/s, "
                   "comma-separated from 0 (default 0,2.5,5,7.5,10)")
    b.add_argument("--max-frequency", type=float, help="the highest wave frequency, rad/s "
                   "(default: the wave a tenth of the hull long)")
    b.add_argument("--frequency-step", type=float, default=0.05, help="rad/s (default 0.05)")
    b.add_argument("--heading-step", type=float, default=15.0, help="deg, dividing 180 "
                   "(default 15)")
    b.add_argument("--rho", type=float, default=1025.0, help="water density, kg/m^3")
    b.add_argument("--jobs", type=int, default=1, help="Capytaine's processes (default 1)")
    b.add_argument("--out", required=True, help="the database to write (.npz)")
    force(b)
    b.set_defaults(func=cmd_ship_build)
