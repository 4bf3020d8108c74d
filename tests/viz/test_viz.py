import numpy as np
import pytest
from matplotlib.patches import Circle, Polygon
from PIL import Image
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.fields.grid import Grid
from pfnav.viz import (
    animate,
    draw_contour,
    draw_field,
    draw_path,
    draw_quiver,
    draw_surface,
    new_axes,
    plot_kind,
    save_figure,
    write_paper_figures,
)
from pfnav.viz.fields import default_ceiling

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def paper3():
    s = pfnav.load_scenario("paper-3")
    return s, pfnav.plan(s)


def test_field_draws_one_patch_per_obstacle_and_its_influence():
    s = pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.2, 1.0], "obstacles": [
        [0.5, 0.5], {"center": [0.8, 0.5]}, {"center": [0.8, 0.9], "shape": "disc", "size": 0.1}]})
    ax = new_axes()
    drawn = draw_field(s, ax)
    assert len(drawn["obstacles"]) == len(s.obstacles) == 3
    assert isinstance(drawn["obstacles"][1], Polygon) and isinstance(drawn["obstacles"][2], Circle)
    assert drawn["obstacles"][2].get_radius() == pytest.approx(0.05)
    # centre distance: the influence boundary is the circle of radius d0 about the centre
    ring = drawn["influence"][1].get_xy()
    assert np.linalg.norm(ring - (0.8, 0.5), axis=1) == pytest.approx(0.14)
    assert tuple(drawn["ball"].center) == (1.2, 1.0)
    assert all(p.axes is ax for p in drawn["obstacles"])


def test_path_line_is_the_planned_path(paper3):
    s, r = paper3
    drawn = draw_path(s, r, new_axes(), footprints=5)
    np.testing.assert_array_equal(drawn["path"].get_xydata(), r.path[:, :2])
    assert len(drawn["footprints"]) == 5
    assert drawn["footprints"][0].get_xy()[:4] == pytest.approx(
        pfnav.geometry.square_corners(r.path[0], s.robot_size / 2))
    assert tuple(drawn["minimum"].get_xydata()[0]) == pytest.approx(r.minimum)


def test_surface_values_are_the_fields_on_the_same_grid():
    s = pfnav.load_scenario("paper-1")
    drawn = draw_surface(s, s.repulsion(), resolution=0.05, ceiling=1.0)
    grid = Grid.over(s.field_size, 0.05)
    np.testing.assert_array_equal(drawn["grid"].x, grid.x)
    np.testing.assert_allclose(drawn["values"], np.minimum(s.repulsion().value(grid.points), 1.0))
    assert drawn["values"].max() == 1.0  # the peaks are clipped
    drawn["axes"].figure.canvas.draw()  # 3-D polygons are projected at draw time
    assert len(drawn["surface"].get_paths()) == (len(grid.x) - 1) * (len(grid.y) - 1)


def test_contour_and_quiver_show_the_field(paper3):
    s, _ = paper3
    drawn = draw_contour(s, resolution=0.05)
    grid = Grid.over(s.field_size, 0.05)
    expected = np.minimum(s.potential().value(grid.points), default_ceiling(s))
    np.testing.assert_allclose(drawn["values"], expected)
    np.testing.assert_allclose(drawn["image"].get_array().reshape(expected.shape), expected)
    q = draw_quiver(s, spacing=0.1)
    np.testing.assert_allclose(q["forces"], s.potential().force(q["grid"].points))
    u = q["quiver"].U.reshape(q["forces"].shape[:2])
    np.testing.assert_allclose(u, q["forces"][..., 0] / np.linalg.norm(q["forces"], axis=-1))


@pytest.mark.parametrize("kind", ["path", "contour", "quiver", "surface"])
def test_every_kind_writes_png_and_svg(tmp_path, paper3, kind):
    s, r = paper3
    fig = plot_kind(s, r, kind)
    assert save_figure(fig, tmp_path / "a.png").read_bytes()[:8] == PNG
    if kind == "path":
        assert b"<svg" in save_figure(fig, tmp_path / "a.svg").read_bytes()[:500]


def test_paper_figures_draw_the_plans_they_are_given(tmp_path, paper3):
    # viz plans nothing: the figures are drawn from the scene and plans handed in.
    s, r = paper3
    written = write_paper_figures(tmp_path / "figs", s, [(7, "Experiment III", s, r)])
    assert [p.name for p in written] == [
        "fig2-attractive.png", "fig3-repulsive.png", "fig4-total.png", "fig7-paper-3.png"]
    for p in written:
        assert p.read_bytes()[:8] == PNG


@pytest.mark.slow
def test_paper_figures_are_written(tmp_path):
    from pfnav.paper import write_figures

    written = write_figures(tmp_path / "figs")
    assert [p.name for p in written] == [
        "fig2-attractive.png", "fig3-repulsive.png", "fig4-total.png",
        "fig5-paper-1.png", "fig6-paper-2.png", "fig7-paper-3.png"]
    for p in written:
        assert p.read_bytes()[:8] == PNG
        assert Image.open(p).size[0] > 400


@pytest.mark.slow
def test_gif_has_the_expected_frames(tmp_path, paper3):
    s, r = paper3
    movie = animate(s, r, tmp_path / "a.gif", seconds=2, fps=3)
    assert movie.frames == 6 and movie.fps == pytest.approx(100 / 33)
    with Image.open(movie.path) as gif:
        assert gif.format == "GIF" and gif.n_frames == 6
        assert gif.info["duration"] == 330  # ms a frame, as the file stores it
    assert movie.bytes == movie.path.stat().st_size < 5 * 1024 * 1024


@pytest.mark.slow
@pytest.mark.parametrize("seconds,fps", [(10, 15), (3, 10), (2, 60)])
def test_a_gif_plays_for_the_seconds_asked(tmp_path, paper3, seconds, fps):
    s, r = paper3
    movie = animate(s, r, tmp_path / "a.gif", seconds=seconds, fps=fps)
    with Image.open(movie.path) as gif:
        played = sum(_frame_ms(gif, k) for k in range(gif.n_frames)) / 1000
    assert played == pytest.approx(seconds, rel=0.05)
    assert movie.seconds == pytest.approx(played, rel=1e-6)


def _frame_ms(gif, k):
    gif.seek(k)
    return gif.info["duration"]


def test_cli_figure_commands(tmp_path):
    runner = CliRunner()
    r = runner.invoke(app, ["plot", "paper-1", "--out", str(tmp_path / "c.png"), "--kind", "quiver"])
    assert r.exit_code == 0 and (tmp_path / "c.png").read_bytes()[:8] == PNG
    # The plan's line on standard output, "wrote" on standard error, as for every command.
    assert r.stdout.startswith("paper-1: reached") and r.stderr == f"wrote {tmp_path / 'c.png'}\n"
    r = runner.invoke(app, ["plot", "paper-1", "--out", str(tmp_path / "c.png"), "--kind", "3d"])
    assert r.exit_code == 2 and "allowed: path, contour, quiver, surface" in r.stderr
    r = runner.invoke(app, ["animate", "paper-3", "--out", str(tmp_path / "a.gif"),
                            "--seconds", "1", "--fps", "2"])
    assert r.exit_code == 0 and "2 frames" in r.stderr and r.stderr.startswith("wrote ")
    assert r.stdout.startswith("paper-3: local minimum")
    r = runner.invoke(app, ["animate", "paper-3", "--out", str(tmp_path / "a.avi")])
    assert r.exit_code == 2 and "allowed: .gif, .mp4" in r.stderr
    (tmp_path / "file").write_text("")
    r = runner.invoke(app, ["figures", "--out", str(tmp_path / "file")])
    assert r.exit_code == 2 and "is a file" in r.stderr


def test_mp4_when_ffmpeg_is_there(tmp_path, paper3):
    from matplotlib.animation import writers

    if not writers.is_available("ffmpeg"):
        pytest.skip("ffmpeg is not on the PATH (the missing-writer message is tested apart)")
    s, r = paper3
    movie = animate(s, r, tmp_path / "a.mp4", seconds=1, fps=4)
    assert movie.frames == 4
    assert movie.path.read_bytes()[4:8] == b"ftyp"


def test_mp4_without_ffmpeg_is_a_clear_error(tmp_path, paper3, monkeypatch):
    from matplotlib.animation import writers

    from pfnav.errors import OutputError

    monkeypatch.setattr(writers, "is_available", lambda name: False)
    s, r = paper3
    with pytest.raises(OutputError, match="MP4 needs ffmpeg on the PATH"):
        animate(s, r, tmp_path / "a.mp4")
    assert not (tmp_path / "a.mp4").exists()


@pytest.mark.slow
def test_a_run_is_drawn_with_its_tracks_coloured_by_time(tmp_path):
    from matplotlib.collections import LineCollection

    from pfnav.robot import simulate
    from pfnav.viz.run import animate_run, draw_run, plot_run

    s = pfnav.load_scenario({"start": [0.2, 0.65, 0], "goal": [1.2, 0.65],
                             "obstacles": [{"center": [0.7, 1.0], "velocity": [0.0, -0.5]}]})
    run = simulate(s)
    drawn = draw_run(s, run)
    track = drawn["robot_track"]
    assert isinstance(track, LineCollection) and len(track.get_segments()) == run.ticks
    np.testing.assert_allclose(track.get_array(), run.times[:-1])
    np.testing.assert_allclose(track.get_segments()[0], run.poses[:2, :2])
    assert len(drawn["obstacle_tracks"]) == 1 and drawn["colorbar"] is not None
    assert save_figure(plot_run(s, run), tmp_path / "run.png").read_bytes()[:8] == PNG
    gif = animate_run(s, run, tmp_path / "run.gif")
    with Image.open(gif) as im:
        played = 0
        for k in range(im.n_frames):
            im.seek(k)
            played += im.info["duration"]
    assert played / 1000 == pytest.approx(run.time, rel=0.1, abs=0.05)


@pytest.mark.slow
def test_simulate_writes_its_plot_and_gif(tmp_path):
    r = CliRunner().invoke(app, ["simulate", "paper-1", "--plot", str(tmp_path / "r.svg"),
                                 "--gif", str(tmp_path / "r.gif")])
    assert r.exit_code == 0 and "wrote" in r.stderr
    assert (tmp_path / "r.gif").read_bytes()[:3] == b"GIF"
    r = CliRunner().invoke(app, ["simulate", "paper-1", "--gif", str(tmp_path / "r.avi")])
    assert r.exit_code == 2 and "allowed: .gif" in r.stderr


def test_the_gif_writer_keeps_palette_frames_and_writes_the_same_file(tmp_path):
    from matplotlib.animation import FuncAnimation, PillowWriter

    from pfnav.viz.animate import gif_writer

    def movie():
        ax = new_axes(3.0, dpi=40)
        (line,) = ax.plot([0, 1], [0, 1], color="tab:red")

        def update(k):
            line.set_data([0, 1], [0, k / 4])
            return [line]

        return FuncAnimation(ax.figure, update, frames=5, blit=False)

    ours, theirs = gif_writer(10.0), PillowWriter(fps=10)
    kept = []
    grab = type(ours).grab_frame

    def watching(self, **kw):
        grab(self, **kw)
        kept.append(self._frames[-1].mode)

    type(ours).grab_frame = watching
    movie().save(tmp_path / "ours.gif", writer=ours, dpi=40)
    movie().save(tmp_path / "theirs.gif", writer=theirs, dpi=40)
    assert kept == ["P"] * 5  # a byte a pixel held, not three
    assert (tmp_path / "ours.gif").read_bytes() == (tmp_path / "theirs.gif").read_bytes()
