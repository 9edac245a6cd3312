"""The frames of docs/aircraft.md drawn from the models the loader builds (MjSpec, the rotors'
discs and arms): docs/figures/frames.png.

    MUJOCO_GL=osmesa python scripts/frame_figures.py [--out docs/figures/frames.png]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "osmesa")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402

from mjlander import config  # noqa: E402
from mjlander.vehicle import model  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FRAMES = (("paper", 0.75, "paper (Table 1, rudders)"), ("hexa_x", 1.0, "hexa_x"),
          ("octo_x", 1.3, "octo_x"), ("x8", 1.0, "x8 (coaxial)"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures" / "frames.png"))
    args = ap.parse_args()
    fig, axes = plt.subplots(1, len(FRAMES), figsize=(12, 3.2))
    for ax, (layout, arm, title) in zip(axes, FRAMES):
        v = config.Vehicle(arm_length=arm, frame=config.Frame(layout=layout))
        plant = model.load(v, with_deck=False)
        m = plant.model
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        cam = mujoco.MjvCamera()
        cam.lookat[:] = [0.0, 0.0, -0.1]
        cam.distance, cam.elevation, cam.azimuth = 3.2 + 1.2 * arm, -40.0, 135.0
        with mujoco.Renderer(m, 300, 400) as r:
            r.update_scene(d, cam)
            ax.imshow(r.render())
        ax.set_title(f"{title}: {len(plant.thrust_ids)} rotors", fontsize=10)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
