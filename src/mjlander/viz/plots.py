"""The paper's figures (13-17) from a recorded run: matplotlib, Agg backend, PNG.

Each plot function draws on an ``ax`` it is given and never calls ``plt.show()``. Maps are drawn
with north up and east to the right (world x north, y west, so east = -y).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mjlander.core.files import atomic  # noqa: E402
from mjlander.tasks.landing.phases import Phase  # noqa: E402

PHASE_NAMES = tuple(p.title for p in Phase)
PHASE_COLORS = ("#dddddd", "#c6dbef", "#9ecae1", "#fdd0a2", "#fc9272", "#a1d99b", "#74c476",
                "#31a354")


def _east_north(p: np.ndarray):
    return -p[:, 1], p[:, 0]


def plot_topdown(ax, s: dict) -> None:
    """Path against the reference, seen from above (Figures 13-14)."""
    e, n = _east_north(s["pos_ref"])
    ax.plot(e, n, "k--", lw=1, label="reference")
    e, n = _east_north(s["pos"])
    ax.plot(e, n, lw=1, label="vehicle")
    ax.set_xlabel("east, m")
    ax.set_ylabel("north, m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")


def plot_path3d(ax, s: dict) -> None:
    """3D path against the reference (spiral climb)."""
    for key, style, label in (("pos_ref", "k--", "reference"), ("pos", "-", "vehicle")):
        e, n = _east_north(s[key])
        ax.plot(e, n, s[key][:, 2], style, lw=1, label=label)
    ax.set_xlabel("east, m")
    ax.set_ylabel("north, m")
    ax.set_zlabel("up, m")
    ax.legend(loc="best")


def plot_error(ax, s: dict, window_start: float | None = None) -> None:
    """3D position error against time."""
    err = np.linalg.norm(s["pos"] - s["pos_ref"], axis=1)
    ax.plot(s["t"], err, lw=0.8)
    if window_start is not None:
        ax.axvline(window_start, color="k", ls=":", lw=1, label="Table 4 window")
        ax.legend(loc="best")
    ax.set_yscale("log")
    ax.set_xlabel("time, s")
    ax.set_ylabel("3D position error, m")


def _phase_bands(ax, t: np.ndarray, phase: np.ndarray) -> None:
    change = np.flatnonzero(np.diff(phase)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(t) - 1]])
    seen = set()
    for a, b in zip(starts, ends):
        p = int(phase[a])
        ax.axvspan(t[a], t[b], color=PHASE_COLORS[p], alpha=0.5, lw=0,
                   label=PHASE_NAMES[p] if p not in seen else None)
        seen.add(p)


def plot_landing_timeline(ax, s: dict, report: dict | None = None) -> None:
    """Vehicle and deck height with the phases and the touchdown (Figure 17)."""
    t = s["t"]
    _phase_bands(ax, t, s["phase"])
    ax.plot(t, s["deck_pos"][:, 2], color="#08519c", lw=1.2, label="deck")
    ax.plot(t, s["pos"][:, 2], color="k", lw=1.2, label="vehicle")
    if report and report.get("first_contact_time") is not None:
        ax.axvline(report["first_contact_time"], color="r", lw=1, label="touchdown")
    ax.set_xlabel("time, s")
    ax.set_ylabel("height, m")
    ax.legend(loc="upper right", fontsize=7, ncol=2)
    if "deck_roll" in s:   # a rolling deck (spectral sea): its roll and pitch on a second axis
        ang = ax.twinx()
        ang.plot(t, np.degrees(s["deck_roll"]), color="#d95f02", lw=0.8, label="deck roll")
        ang.plot(t, np.degrees(s["deck_pitch"]), color="#7570b3", lw=0.8, label="deck pitch")
        ang.set_ylabel("deck angle, deg")
        ang.legend(loc="lower right", fontsize=7, ncol=2)


def plot_approach(ax, s: dict) -> None:
    """Top-down approach to the moving ship (Figure 16)."""
    e, n = _east_north(s["deck_pos"])
    ax.plot(e, n, color="#08519c", lw=2, label="ship (landing spot)")
    e, n = _east_north(s["pos"])
    ax.plot(e, n, color="k", lw=1, label="vehicle")
    ax.plot(e[0], n[0], "ko")
    ax.plot(e[-1], n[-1], "r*", ms=10, label="touchdown")
    ax.set_xlabel("east, m")
    ax.set_ylabel("north, m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")


def plot_contact_force(ax, s: dict, report: dict | None = None, weight: float | None = None,
                       before: float = 1.0, after: float = 6.0) -> None:
    """Total gear-deck normal force around touchdown (peak per 10 ms control step)."""
    t = s["t"]
    f = s["contact_force"]
    tc = report.get("first_contact_time") if report else None
    if tc is None:
        nz = np.flatnonzero(f > 0)
        tc = t[nz[0]] if len(nz) else t[-1]
    w = (t >= tc - before) & (t <= tc + after)
    ax.plot(t[w], f[w], lw=1)
    if weight:
        ax.axhline(weight, color="k", ls=":", lw=1, label="weight")
        ax.axhline(3 * weight, color="r", ls=":", lw=1, label="3 g")
        ax.legend(loc="best")
    ax.set_xlabel("time, s")
    ax.set_ylabel("normal force, N")


def save_figure(fig, path: Path, dpi: int = 110) -> Path:
    """Lay out, write atomically (a temporary name, then rename) and close a figure."""
    path = Path(path)
    fig.tight_layout()
    try:
        with atomic(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def _one(out: Path, name: str, suffix: str, size, title: str, draw, projection=None) -> Path:
    """One figure: draw(ax) on a new figure of the given size, titled, saved as NAME_SUFFIX.png."""
    fig = plt.figure(figsize=size)
    ax = fig.add_subplot(projection=projection)
    draw(ax)
    ax.set_title(f"{name}: {title}")
    return save_figure(fig, Path(out) / f"{name}_{suffix}.png")


def write_flight_plots(out: Path, s: dict, name: str, window_start: float | None) -> list[Path]:
    """Figures for a path-following run."""
    paths = [_one(out, name, "topdown", (5, 5), "top-down path", lambda ax: plot_topdown(ax, s))]
    if np.ptp(s["pos_ref"][:, 2]) > 1e-6:
        paths.append(_one(out, name, "path3d", (6, 5), "3D path",
                          lambda ax: plot_path3d(ax, s), projection="3d"))
    paths.append(_one(out, name, "error", (7, 3.5), "position error",
                      lambda ax: plot_error(ax, s, window_start)))
    return paths


def write_landing_plots(out: Path, s: dict, name: str, report: dict,
                        weight: float) -> list[Path]:
    """Figures for a landing run."""
    return [
        _one(out, name, "timeline", (8, 3.8), "descent timed to a wave crest",
             lambda ax: plot_landing_timeline(ax, s, report)),
        _one(out, name, "approach", (5.5, 5), "approach to the ship",
             lambda ax: plot_approach(ax, s)),
        _one(out, name, "contact_force", (7, 3.5), "contact force at touchdown",
             lambda ax: plot_contact_force(ax, s, report, weight)),
        _one(out, name, "error", (7, 3.5), "distance to the setpoint",
             lambda ax: plot_error(ax, s)),
    ]
