"""Headless video and the paper's figures."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mjlander import cli, config, model, plots, simulation
from mjlander.render import RenderError, frame_indices, render_video


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    from tests.conftest import SCENARIOS

    sc = config.load_scenario(SCENARIOS / "spiral_wind.yaml")
    sc = sc.replace(simulation=config.Simulation(duration=1.0))
    res = simulation.run_flight(sc, [0])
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

    out = subprocess.run([sys.executable, "-c", "import sys, mjlander.cli; "
                          "print('mujoco' in sys.modules)"], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
