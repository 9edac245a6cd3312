"""Headless MP4 of a finished run: replays the recorded states with mj_forward.

Rendering never changes the physics: it reads the recorded ``qpos`` rows and the recorded
channels (phase, deck, wind) of a run and draws them. The OpenGL backend is chosen before MuJoCo
is imported: ``MUJOCO_GL`` if set, else EGL where a GPU is present, else OSMesa.
"""

from __future__ import annotations

import ctypes.util
import math
import os
import weakref
from pathlib import Path

import numpy as np

from mjlander.core.files import atomic
from mjlander.tasks.landing.phases import Phase

PHASES = tuple(p.title for p in Phase)


class RenderError(RuntimeError):
    """No OpenGL backend could render (the message says what to install)."""


def choose_backend() -> str:
    """Set MUJOCO_GL (if unset) to egl on a machine with a GPU, else osmesa; return it.

    Must run before the first ``import mujoco``.
    """
    if os.environ.get("MUJOCO_GL"):
        return os.environ["MUJOCO_GL"]
    gpu = any(os.path.exists(p) for p in ("/dev/nvidia0", "/dev/dri/renderD128"))
    backend = "egl" if gpu and ctypes.util.find_library("EGL") else "osmesa"
    os.environ["MUJOCO_GL"] = backend
    if backend == "osmesa":
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    return backend


def _renderer(model, height: int, width: int):
    import mujoco

    try:
        r = mujoco.Renderer(model, height, width)
    except Exception as e:  # noqa: BLE001 - any GL failure becomes one clear line
        backend = os.environ.get("MUJOCO_GL", "?")
        hint = ("apt-get install -y libosmesa6" if backend == "osmesa"
                else "apt-get install -y libegl1 (and a GPU driver)")
        raise RenderError(f"cannot render with MUJOCO_GL={backend}: {e}; try: {hint}, "
                          "or set MUJOCO_GL=osmesa") from None
    r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
    r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
    return r


def frame_indices(t: np.ndarray, fps: float, speedup: float) -> np.ndarray:
    """Recording rows to show: one frame every speedup / fps simulated seconds."""
    n = int(math.floor((t[-1] - t[0]) / speedup * fps + 1e-9))
    n = max(n, 1)
    want = t[0] + np.arange(n) * speedup / fps
    return np.clip(np.searchsorted(t, want - 1e-9), 0, len(t) - 1)


INSET_SECONDS = 8.0     # s before first contact with the side view of the deck
INSET_AFTER = 3.0       # s after it
INSET_SCALE = 0.36      # of the frame's width and height
INSET_EVERY = 3         # the side view is drawn every third frame (it costs a second render)
INSET_SEA_HALF = 4      # its sea: tiles each side of the spot
SMOOTH_GAP = 0.1        # s: a live view's frames further apart are framed each alone

# the chase camera keeps the vehicle within this fraction of the half field of view (vertical,
# the narrower), plus VEHICLE_MARGIN m for the vehicle's own size
FRAME_FRACTION = 0.7
VEHICLE_MARGIN = 2.0    # m


class Camera:
    """Chase (keeps vehicle and deck in view) or wide (fixed orientation, far) free camera.

    Args:
      kind: "chase" or "wide".
      fovy: the model's vertical field of view, deg (model.vis.global_.fovy).
    """

    def __init__(self, kind: str, fovy: float = 45.0):
        import mujoco

        if kind not in ("chase", "wide"):
            raise ValueError(f"camera must be 'chase' or 'wide', got {kind!r}")
        self.kind = kind
        self._tan = math.tan(math.radians(fovy) / 2 * FRAME_FRACTION)
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._az = None
        self._look = None

    def snap(self) -> None:
        """Forget the smoothing: the next update frames its instant alone."""
        self._az = self._look = None

    def update(self, vehicle: np.ndarray, deck: np.ndarray | None, deck_yaw: float | None):
        c = self.cam
        if deck is None:
            look, sep, az = vehicle, 0.0, 135.0
        else:
            sep = float(np.linalg.norm(vehicle - deck))
            # the look point: between vehicle and deck near the ship, nearer the vehicle far
            # out (continuous, so the shot does not jump)
            w = 0.5 + 0.3 * min(max((sep - 40.0) / 40.0, 0.0), 1.0)
            look = w * vehicle + (1 - w) * deck
            az = math.degrees(deck_yaw) + 150.0
        if self.kind == "wide":
            c.azimuth, c.elevation = 135.0, -25.0
            c.distance = max(60.0, 1.3 * sep)
        self._look = look if self._look is None else 0.7 * self._look + 0.3 * look
        if self.kind == "chase":
            # smooth the azimuth, so the shot follows the ship's turn without jitter
            self._az = az if self._az is None else self._az + 0.05 * (
                (az - self._az + 180) % 360 - 180)
            c.azimuth, c.elevation = self._az, -18.0
            # far enough that the vehicle stays inside the frame (the look point lags it, and
            # sits between it and the deck): its offset from the look point within
            # FRAME_FRACTION of the half field of view
            off = float(np.linalg.norm(vehicle - self._look)) + VEHICLE_MARGIN
            c.distance = max(9.0, 1.2 * sep + 6.0, off / self._tan)
        c.lookat[:] = self._look


def _add_arrow(scene, start: np.ndarray, end: np.ndarray, rgba) -> None:
    import mujoco

    if scene.ngeom >= scene.maxgeom or np.linalg.norm(end - start) < 1e-6:
        return
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.zeros(9),
                        np.asarray(rgba, dtype=np.float32))
    mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, 0.08, start, end)
    scene.ngeom += 1


def _sink_static_sea(scene, geom_id: int, z: float) -> None:
    """The model's flat sea plane (a visual backdrop) moved down to z m in this frame's scene,
    below the troughs of the moving sea drawn over it."""
    import mujoco

    for i in range(scene.ngeom):
        g = scene.geoms[i]
        if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.objid == geom_id:
            g.pos[2] = z


def _add_marker(scene, pos: np.ndarray, rgba, size: float = 0.12) -> None:
    import mujoco

    if scene.ngeom >= scene.maxgeom:
        return
    mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE,
                        np.array([size, 0, 0]), np.asarray(pos, dtype=float),
                        np.eye(3).ravel(), np.asarray(rgba, dtype=np.float32))
    scene.ngeom += 1


def _overlay(img: np.ndarray, lines: list[str]) -> np.ndarray:
    from PIL import Image, ImageDraw

    im = Image.fromarray(img)
    draw = ImageDraw.Draw(im)
    h = 14
    draw.rectangle([4, 4, 8 + 7 * max(len(s) for s in lines), 8 + h * len(lines)],
                   fill=(0, 0, 0))
    for j, s in enumerate(lines):
        draw.text((8, 6 + h * j), s, fill=(255, 255, 255))
    return np.asarray(im)


def render_video(plant, series: dict, path: str | Path, *, width: int = 640, height: int = 360,
                 fps: float = 30.0, speedup: float = 1.0, camera: str = "chase",
                 progress=None, still: tuple[float, str | Path] | None = None,
                 sea=None, inset: float = INSET_SECONDS) -> int:
    """Write an H.264 MP4 of one recorded run; return the number of frames.

    Args:
      plant: the mjlander.vehicle.model.Plant the run used (rebuilt from its resolved config).
      series: one simulation's recording (``Recording.select``): t, qpos, wind, ... and, for a
        landing, phase, deck_pos, deck_vel, deck_yaw.
      path: output .mp4.
      width, height: pixels. fps: frames per second of the video. speedup: simulated seconds per
        video second.
      camera: "chase" or "wide".
      still: (t s, path.png): also write the video's frame nearest to t as a PNG.
      sea: a mjlander.viz.sea_surface.SeaSurface: the moving sea drawn about the ship (a landing).
      inset: s before first contact (to INSET_AFTER s after) during which a landing's frames
        carry a picture-in-picture: a fixed side view of the deck, where the wave timing shows
        (0: none).
    """
    import imageio.v2 as imageio
    import mujoco

    if width % 16 or height % 8:
        raise ValueError(f"width must be a multiple of 16 and height of 8, got {width}x{height}")
    m = plant.model
    d = mujoco.MjData(m)
    t = series["t"]
    idx = frame_indices(t, fps, speedup)
    r = _renderer(m, height, width)
    cam = Camera(camera, float(m.vis.global_.fovy))
    side = _inset_window(series, inset)
    small = _renderer(m, _even(height * INSET_SCALE, 8), _even(width * INSET_SCALE, 16)) \
        if side is not None else None
    inset_img = None
    with atomic(path) as tmp:
        writer = imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7,
                                    pixelformat="yuv420p", macro_block_size=8)
        try:
            k_still = None if still is None else \
                int(idx[np.argmin(np.abs(t[idx] - still[0]))])
            for n, k in enumerate(idx):
                img = _frame(r, m, d, plant, cam, series, k, sea)
                if side is not None and side[0] <= t[k] <= side[1]:
                    if n % INSET_EVERY == 0 or inset_img is None:   # at a third of the rate
                        inset_img = _side_view(small, d, series, k, sea)
                    img = _with_inset(img, inset_img)
                writer.append_data(img)
                if k == k_still:
                    with atomic(still[1]) as png:
                        imageio.imwrite(png, img)
                if progress:
                    progress(n + 1, len(idx))
        finally:
            writer.close()
            r.close()
            if small is not None:
                small.close()
    return len(idx)


class LiveView:
    """Frames of a running simulation, drawn as the video draws a recording's rows (the chase or
    wide camera, the moving sea, the wind arrow, the setpoint and the text overlay): the
    Gymnasium environments' render_mode "rgb_array".

    Args:
      plant: the simulation's mjlander.vehicle.model.Plant.
      width, height: pixels.
      camera: "chase" or "wide".
      sea: a mjlander.viz.sea_surface.SeaSurface for a landing (None: the model's flat sea).
    """

    def __init__(self, plant, width: int = 640, height: int = 360, camera: str = "chase",
                 sea=None):
        import mujoco

        self.plant, self.sea = plant, sea
        self._d = mujoco.MjData(plant.model)
        self._r = _renderer(plant.model, height, width)
        self._cam = Camera(camera, float(plant.model.vis.global_.fovy))
        # freed at the latest at exit, while the GL backend is still loaded (a Renderer left
        # to its __del__ at shutdown fails inside MuJoCo)
        self._close = weakref.finalize(self, self._r.close)
        self._t: float | None = None

    def frame(self, state: dict) -> np.ndarray:
        """The frame of one instant: state holds a recording row's channels (t s, qpos, wind
        m/s, pos_ref m, pos m, vel m/s and, for a landing, phase, deck_pos m, deck_vel m/s,
        deck_yaw rad); (height, width, 3) uint8."""
        series = {k: np.asarray(v)[None] for k, v in state.items()}
        t = float(state["t"])
        if self._t is None or not 0.0 <= t - self._t <= SMOOTH_GAP:
            self._cam.snap()   # frames far apart: no smoothing across the gap
        self._t = t
        return _frame(self._r, self.plant.model, self._d, self.plant, self._cam, series, 0,
                      self.sea)

    def close(self) -> None:
        self._close()


def _even(x: float, mult: int) -> int:
    return max(mult, int(x) // mult * mult)


def _inset_window(series: dict, inset: float) -> tuple[float, float] | None:
    """The times (s) of a landing's picture-in-picture: from inset s before the first recorded
    touchdown phase to INSET_AFTER s after; None for a flight, no touchdown or inset 0."""
    if inset <= 0 or "phase" not in series:
        return None
    down = np.flatnonzero(np.asarray(series["phase"]) >= int(Phase.TOUCHDOWN))
    if len(down) == 0:
        return None
    tc = float(series["t"][down[0]])
    return tc - inset, tc + INSET_AFTER


def _side_view(r, d, series: dict, k: int, sea) -> np.ndarray:
    """The deck from its port side, level, fixed to the deck (d: the MjData of this frame)."""
    import mujoco

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    deck = series["deck_pos"][k]
    cam.lookat[:] = deck + np.array([0.0, 0.0, 2.0])
    cam.azimuth = math.degrees(float(series["deck_yaw"][k])) - 90.0   # from port, looking across
    cam.elevation, cam.distance = -3.0, 24.0
    r.update_scene(d, cam)
    if sea is not None:   # the near sea only: the view looks across the deck from 24 m
        _sink_static_sea(r.scene, mujoco.mj_name2id(d.model, mujoco.mjtObj.mjOBJ_GEOM, "sea"),
                         sea.level - 0.55 * sea.height_range)
        sea.draw(r.scene, float(series["t"][k]), deck, series["deck_vel"][k],
                 float(series["deck_yaw"][k]), half=INSET_SEA_HALF)
    return _overlay(r.render(), ["side view of the deck"])


def _with_inset(img: np.ndarray, small: np.ndarray) -> np.ndarray:
    """small pasted into img's lower right corner with a white border."""
    out = img.copy()
    h, w = small.shape[:2]
    y0, x0 = out.shape[0] - h - 8, out.shape[1] - w - 8
    out[y0 - 2:y0 + h + 2, x0 - 2:x0 + w + 2] = 255
    out[y0:y0 + h, x0:x0 + w] = small
    return out


def _frame(r, m, d, plant, cam, series: dict, k: int, sea=None) -> np.ndarray:
    """Row k of a recording drawn: the scene from cam, the moving sea (sea, a SeaSurface), the
    wind arrow, the setpoint marker and the text overlay."""
    import mujoco

    t = series["t"]
    landing = "deck_pos" in series
    d.qpos[:] = series["qpos"][k]
    mujoco.mj_forward(m, d)
    veh = d.xpos[plant.body].copy()
    deck = series["deck_pos"][k] if landing else None
    dyaw = float(series["deck_yaw"][k]) if landing else None
    cam.update(veh, deck, dyaw)
    r.update_scene(d, cam.cam)
    if sea is not None and landing:
        _sink_static_sea(r.scene, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "sea"),
                         sea.level - 0.55 * sea.height_range)
        sea.draw(r.scene, float(t[k]), deck, series["deck_vel"][k], dyaw)
    wind = series["wind"][k]
    speed = float(np.linalg.norm(wind))
    if speed > 0:
        tip = veh + np.array([0.0, 0.0, 1.5])
        _add_arrow(r.scene, tip, tip + wind * (2.5 / max(speed, 1.0)) * min(speed, 30) / 10,
                   (0.1, 0.8, 1.0, 1.0))
    _add_marker(r.scene, series["pos_ref"][k], (1.0, 0.2, 0.2, 0.8))   # setpoint
    img = r.render()
    lines = [f"t = {t[k]:7.2f} s"]
    if landing:
        ph = PHASES[int(series["phase"][k])]
        hgt = veh[2] - deck[2]
        rel = series["vel"][k][2] - series["deck_vel"][k][2]
        lines[0] += f"   phase: {ph}"
        lines.append(f"height above deck {hgt:6.2f} m   rel. vz {rel:+5.2f} m/s")
    else:
        err = float(np.linalg.norm(series["pos"][k] - series["pos_ref"][k]))
        lines.append(f"position error {err:6.3f} m")
    if speed > 0:
        # nautical direction the wind blows from (world x north, y west)
        frm = math.degrees(math.atan2(wind[1], -wind[0])) % 360
        lines.append(f"wind {speed:5.1f} m/s from {frm:03.0f} deg (arrow: toward)")
    return _overlay(img, lines)
