"""``mjlander ship import``: a user's ship data (a Capytaine dataset, WAMIT output, a BEMIO .h5,
an RAO CSV) into the simulator's response table, which a scenario names as ``ship.response:
SHIP.npz`` (mjlander.world.ship.response_table; docs/own_ship.md)."""

from __future__ import annotations

import math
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


def add_ship_commands(sub, force) -> None:
    """The parser of ``mjlander ship`` and its subcommands (force: adds --force)."""
    s = sub.add_parser("ship", help="bring your own ship: import its hydrodynamic data")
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
