"""The ship's response to waves: heave, roll and pitch transfer functions (RAOs) from the table
that scripts/ship_raos.py computes with Capytaine (models/frigate_rao.npz; no BEM at run time).

A regular wave of amplitude a, frequency omega, met at heading beta (its direction of travel
relative to the bow: 0 following, pi head seas, pi/2 from port... see below) moves the ship's
centre of motion as heave(t) = a |H| cos(omega_e t + arg H + phase of the wave there), and the
same for roll and pitch (rad per m of wave amplitude). The table is for zero forward speed,
evaluated at the wave frequency (the simulator meets the component at its encounter frequency,
mjlander.world.sea.waves.encounter_frequency; applying the zero-speed table there is the usual first
approximation). Surge, sway and yaw oscillations are zero.

Headings beyond the table's [0, pi] mirror it: heave and pitch are the same at beta and
2 pi - beta; roll changes sign. Below the table's lowest frequency (0.1 rad/s) the response is
held at its edge (heave tends to 1: the ship rides long waves); above the highest (2.5 rad/s,
waves under 10 m long, where every response is below 4 % of its peak) it is zero.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mjlander.resources import models_dir

DOFS = ("heave", "roll", "pitch")


class ShipResponse:
    """The RAO table of one hull, interpolated (bilinear in frequency and heading, on the complex
    transfer function, so that the phase never wraps between table points).

    Attributes:
      omega: rad/s, (nw,). heading: rad, (nh,) over [0, pi]. transfer: {dof: (nw, nh) complex}.
      info: the hull's particulars (length, beam, draught m; mass kg; gm, kg, kb m; c44 N m/rad;
        i44, a44_at_natural kg m^2; roll_natural_period s; roll_damping, fraction of critical).
    """

    def __init__(self, path: str | Path | None = None):
        path = Path(path) if path is not None else models_dir() / "frigate_rao.npz"
        with np.load(path) as d:
            self.omega = d["omega"].astype(float)
            self.heading = d["heading"].astype(float)
            self.transfer = {k: d[f"{k}_amplitude"] * np.exp(1j * d[f"{k}_phase"])
                             for k in DOFS}
            self.info = {k: float(d[k]) for k in d.files
                         if d[k].ndim == 0}

    def natural_roll_period(self) -> float:
        """2 pi sqrt((I44 + A44) / C44), s, from the table's hydrostatics and inertia."""
        i = self.info
        return 2 * math.pi * math.sqrt((i["i44"] + i["a44_at_natural"]) / i["c44"])

    def __call__(self, dof: str, omega, beta) -> np.ndarray:
        """The complex transfer function of dof (m/m or rad/m) at wave frequencies omega rad/s
        and headings beta rad (broadcast together)."""
        w, b = np.broadcast_arrays(np.asarray(omega, float), np.asarray(beta, float))
        b = np.mod(b, 2 * math.pi)
        mirror = b > math.pi
        b = np.where(mirror, 2 * math.pi - b, b)
        table = self.transfer[dof]
        wi = np.clip(np.searchsorted(self.omega, w) - 1, 0, len(self.omega) - 2)
        bi = np.clip(np.searchsorted(self.heading, b) - 1, 0, len(self.heading) - 2)
        fw = np.clip((w - self.omega[wi]) / (self.omega[wi + 1] - self.omega[wi]), 0.0, 1.0)
        fb = np.clip((b - self.heading[bi]) / (self.heading[bi + 1] - self.heading[bi]), 0.0,
                     1.0)
        h = ((1 - fw) * (1 - fb) * table[wi, bi] + fw * (1 - fb) * table[wi + 1, bi]
             + (1 - fw) * fb * table[wi, bi + 1] + fw * fb * table[wi + 1, bi + 1])
        h = np.where(w > self.omega[-1], 0.0, h)
        return np.where(mirror & (dof == "roll"), -h, h)
