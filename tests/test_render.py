"""Headless video and the paper's figures."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mjlander import config
from mjlander.app import cli
from mjlander.tasks.path import run_flight
from mjlander.vehicle import model
from mjlander.viz import plots
from mjlander.viz.render import RenderError, frame_indices, render_video


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    from tests.conftest import SCENARIOS

    sc = config.load_scenario(SCENARIOS / "spiral_wind.yaml")
    sc = sc.replace(simulation=config.Simulation(duration=1.0))
    res = run_flight(sc, [0])
    return sc, res.recording.select(0, int(res.end_step[0]))


def test_frame_indices_follow_fps_and_speedup():
    t = np.arange(0, 1.0 + 1e-9, 0.01)
    assert len(frame_indices(t, 30, 1.0)) == 30
    assert len(frame_indices(t, 30, 2.0)) == 15
    np.testing.assert_allclose(t[frame_indices(t, 10, 1.0)], np.arange(10) * 0.1)


@pytest.mark.slow
def test_short_render_gives_an_mp4_with_the_expected_frames(tmp_path, flight):
    import imageio.v2 as imageio

    sc, series = flight
    plant = model.load(sc.vehicle, with_deck=False)
    path = tmp_path / "flight.mp4"
    try:
        n = render_video(plant, series, path, width=320, height=240, fps=30,
                         still=(0.5, tmp_path / "still.png"))
    except RenderError as e:
        pytest.skip(f"no OpenGL backend here: {e}")
    reader = imageio.get_reader(path)
    frames = np.array([f for f in reader])
    reader.close()
    assert n == 30 and frames.shape == (30, 240, 320, 3)
    assert frames.std() > 5                                   # not blank
    assert np.abs(frames[0].astype(int) - frames[-1]).mean() > 0.5   # not all identical
    # replaying never changed the recording
    assert np.array_equal(series["qpos"], flight[1]["qpos"])
    # the still is the video's frame at 0.5 s (frame 15; the video's is H.264-compressed)
    still = imageio.imread(tmp_path / "still.png")
    assert still.shape == (240, 320, 3)
    errs = [np.abs(still.astype(int) - f).mean() for f in frames]
    assert int(np.argmin(errs)) == 15 and errs[15] < 3.0


def test_render_command_rejects_a_directory_without_a_run(tmp_path, capsys):
    rc = cli.main(["render", str(tmp_path), "--video", str(tmp_path / "x.mp4")])
    assert rc == 2
    assert "cannot read scenario" in capsys.readouterr().err


def _landing_series():
    n = 300
    t = np.arange(n) * 0.01
    deck = np.zeros((n, 3))
    deck[:, 2] = np.sin(t)
    pos = deck + [0.0, 0.0, 1.0]
    pos[:, 2] -= t / 3
    phase = np.repeat(np.arange(6), n // 6)
    force = np.where(t > 2.0, 981.0, 0.0)
    return {"t": t, "pos": pos, "pos_ref": pos, "deck_pos": deck, "phase": phase,
            "contact_force": force}


@pytest.mark.parametrize("fn,kind", [
    (plots.plot_topdown, "flight"), (plots.plot_error, "flight"),
    (plots.plot_landing_timeline, "landing"), (plots.plot_approach, "landing"),
    (plots.plot_contact_force, "landing"),
])
def test_each_figure_function_writes_a_png(tmp_path, flight, fn, kind):
    series = flight[1] if kind == "flight" else _landing_series()
    fig, ax = plt.subplots()
    fn(ax, series)
    path = tmp_path / "fig.png"
    fig.savefig(path)
    plt.close(fig)
    assert path.stat().st_size > 5000


def test_3d_path_figure(tmp_path, flight):
    paths = plots.write_flight_plots(tmp_path, flight[1], "spiral", 0.25)
    assert {p.name for p in paths} == {"spiral_topdown.png", "spiral_path3d.png",
                                       "spiral_error.png"}
    assert all(p.stat().st_size > 5000 for p in paths)


def test_the_cli_chooses_the_gl_backend_before_anything_imports_mujoco():
    # MUJOCO_GL must be set before the first import of mujoco: importing the CLI must not
    # import it (a module-level import of a mujoco-using module here broke every video)
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", "import sys, mjlander.app.cli; "
                          "print('mujoco' in sys.modules)"], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.slow
def test_the_chase_camera_keeps_the_vehicle_in_the_frame_in_every_phase():
    # seed 3 of the Table 5 landing at the video's 30 frames per second: the vehicle's
    # direction from MuJoCo's own camera (mjv_updateScene, no OpenGL needed) stays inside 85 %
    # of the half field of view, vertically and horizontally (16:9), in every frame
    import mujoco

    from mjlander.tasks.landing import run_landing
    from mjlander.viz.render import Camera

    sc = config.load_scenario("ship_landing")
    res, _ = run_landing(sc, [3])
    series = res.recording.select(0, int(res.end_step[0]))
    plant = model.for_scenario(sc)
    m, d = plant.model, mujoco.MjData(plant.model)
    fovy = float(m.vis.global_.fovy)
    cam = Camera("chase", fovy)
    scn, opt, pert = mujoco.MjvScene(m, 1000), mujoco.MjvOption(), mujoco.MjvPerturb()
    tan_v = np.tan(np.radians(fovy) / 2)
    tan_h = tan_v * 640 / 360
    worst_v = worst_h = 0.0
    worst_at = {}
    for k in frame_indices(series["t"], 30, 1.0):
        d.qpos[:] = series["qpos"][k]
        mujoco.mj_forward(m, d)
        veh = d.xpos[plant.body].copy()
        cam.update(veh, series["deck_pos"][k], float(series["deck_yaw"][k]))
        mujoco.mjv_updateScene(m, d, opt, pert, cam.cam, mujoco.mjtCatBit.mjCAT_ALL, scn)
        gl = scn.camera[0]
        fwd, up = np.array(gl.forward), np.array(gl.up)
        right = np.cross(fwd, up)
        rel = veh - np.array(gl.pos)
        depth = rel @ fwd
        assert depth > 0
        v, h = abs(rel @ up) / depth / tan_v, abs(rel @ right) / depth / tan_h
        if v > worst_v:
            worst_v, worst_at["v"] = v, series["t"][k]
        if h > worst_h:
            worst_h, worst_at["h"] = h, series["t"][k]
    print(f"vehicle's largest offset from the frame's centre: {worst_v:.2f} of the half height "
          f"(t = {worst_at.get('v', 0):.1f} s), {worst_h:.2f} of the half width "
          f"(t = {worst_at.get('h', 0):.1f} s)")
    assert worst_v < 0.85 and worst_h < 0.85
