"""Seakeeping statistics of the ship at a landing spot: RMS heave, roll, pitch and deck vertical
velocity in an irregular sea, from the spectrum (mjlander.world.sea.waves) and the response table
(mjlander.world.ship.rao), beside the helicopter-operations limits of NATO STANAG 4154.

For a sea S(omega) D(theta) met at speed U and relative heading beta, the motion x of one degree
of freedom has the variance sigma_x^2 = sum over direction bands w_j int |H_x(omega, beta_j)|^2
S(omega) d omega, and the deck's vertical velocity at the spot (x_s forward, y_s to port of the
centre of motion) that of i omega_e (H_heave + y_s H_roll - x_s H_pitch) (small angles; roll
positive to starboard-down, pitch bow-down, Capytaine's right-handed axes), with omega_e the
encounter frequency.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Sea
from mjlander.world.sea.waves import encounter_frequency, spectrum, spreading_weights
from mjlander.world.ship.rao import ShipResponse
from mjlander.world.ship.wave_motion import SPOT_LEVER

# NATO STANAG 4154 helicopter-operations limits (RMS), as the issue and the literature quote them
STANAG_4154 = {"roll_deg": 2.5, "pitch_deg": 1.5, "deck_vertical_velocity": 1.0}
# the paper's deck: 5 m at 0.75 rad/s, a sinusoid: RMS velocity A w / sqrt(2)
PAPER_DECK_VELOCITY_RMS = 5.0 * 0.75 / math.sqrt(2)
SPOT = SPOT_LEVER[:2]   # m, the helideck's landing spot: 45 m aft of the centre of motion
HEADINGS = {"head": 180.0, "bow-quartering": 135.0, "beam": 90.0, "stern": 0.0}


def motion_rms(sea: Sea, ship: ShipResponse, speed: float, beta_deg: float,
               spot: tuple[float, float] = SPOT) -> dict:
    """RMS heave m, roll deg, pitch deg and spot vertical velocity m/s; beta_deg: the mean wave
    direction of travel relative to the bow (180: head seas)."""
    wp = 2 * math.pi / sea.peak_period
    w = np.linspace(0.3 * wp, 6.0 * wp, 4000)
    s = spectrum(sea, w)
    offsets, weights = spreading_weights(sea.spreading, sea.directions)
    var = {"heave": 0.0, "roll": 0.0, "pitch": 0.0, "velocity": 0.0}
    xs, ys = spot
    for off, wt in zip(offsets, weights):
        beta = math.radians(beta_deg) + off
        h = {k: ship(k, w, beta) for k in ("heave", "roll", "pitch")}
        we = encounter_frequency(w, speed, beta)
        z = h["heave"] + ys * h["roll"] - xs * h["pitch"]
        for k in ("heave", "roll", "pitch"):
            var[k] += wt * np.trapezoid(np.abs(h[k]) ** 2 * s, w)
        var["velocity"] += wt * np.trapezoid(np.abs(we * z) ** 2 * s, w)
    return {"heave": math.sqrt(var["heave"]), "roll_deg": math.degrees(math.sqrt(var["roll"])),
            "pitch_deg": math.degrees(math.sqrt(var["pitch"])),
            "deck_vertical_velocity": math.sqrt(var["velocity"])}


def seakeeping_markdown(ship: ShipResponse | None = None, speed: float = 15.0) -> str:
    """The table: sea states 3-7 (JONSWAP, long-crested) by heading at speed m/s."""
    from mjlander.config import SEA_STATES

    ship = ship or ShipResponse()
    lim = STANAG_4154
    lines = [f"RMS motions of the {ship.info['length']:.0f} m frigate at {speed:g} m/s, landing "
             f"spot {-SPOT[0]:g} m aft of the centre of motion; JONSWAP (gamma 3.3), "
             "long-crested. STANAG 4154 limits: roll "
             f"{lim['roll_deg']} deg, pitch {lim['pitch_deg']} deg, deck vertical velocity "
             f"{lim['deck_vertical_velocity']} m/s (RMS); the paper's sinusoidal deck: "
             f"{PAPER_DECK_VELOCITY_RMS:.2f} m/s RMS. Bold: over a limit.", "",
             "| sea state (Hs, Tp) | heading | heave, m | roll, deg | pitch, deg | deck vertical "
             "velocity, m/s |", "|---|---|---|---|---|---|"]
    for state, (hs, tp) in SEA_STATES.items():
        sea = Sea(sea_state=state)
        for name, beta in HEADINGS.items():
            r = motion_rms(sea, ship, speed, beta)

            def f(key, v, fmt="{:.2f}"):
                text = fmt.format(v)
                return f"**{text}**" if key in lim and v > lim[key] else text

            lines.append(f"| {state} ({hs} m, {tp} s) | {name} | {r['heave']:.2f} | "
                         f"{f('roll_deg', r['roll_deg'])} | {f('pitch_deg', r['pitch_deg'])} | "
                         f"{f('deck_vertical_velocity', r['deck_vertical_velocity'])} |")
    return "\n".join(lines)

