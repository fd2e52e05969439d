"""`edmd movie`: a GIF or MP4 of a run file's snapshots, and its one-line refusals."""

import numpy as np
import pytest
from PIL import Image

from edmd import simulate
from edmd.cli import main
from edmd.plots.movie import _load, _Movie, write_movie
from edmd.sim.spec import RunSpec

SMALL = dict(lx=4, ly=4, collisions=640, snapshot_every=16, log_energy_stride=1, seed=1)
SNAPSHOTS = 640 // 16 + 1  # the first at n_col = 0


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three small runs: with snapshots, without, and of rough disks that rotate."""
    folder = tmp_path_factory.mktemp("movie")
    paths = {"plain": folder / "plain.h5", "bare": folder / "bare.h5",
             "rough": folder / "rough.h5"}
    simulate(RunSpec(**SMALL), out=paths["plain"])
    simulate(RunSpec(lx=4, ly=4, collisions=64, seed=1), out=paths["bare"])
    simulate(RunSpec(**SMALL, moment_of_inertia=0.5), out=paths["rough"])
    return paths


def gif_frames(path):
    with Image.open(path) as im:
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB")))
    return frames


def test_gif_has_one_frame_per_used_snapshot_and_the_cursor_moves(runs, tmp_path):
    out = tmp_path / "plain.gif"
    assert write_movie(runs["plain"], out, every=4, fps=10, dpi=60) == -(-SNAPSHOTS // 4)
    frames = gif_frames(out)
    assert len(frames) == -(-SNAPSHOTS // 4)
    assert not (tmp_path / "plain.part.gif").exists()
    # The strip's cursor (and the disks) move: no two frames alike.
    assert not np.array_equal(frames[0], frames[-1])
    assert len({f.tobytes() for f in frames}) == len(frames)


def test_mp4_through_the_cli_with_the_displacement_field(runs, tmp_path, capsys):
    import imageio_ffmpeg

    out = tmp_path / "plain.mp4"
    assert main(["movie", str(runs["plain"]), "--out", str(out), "--every", "2", "--lag", "4",
                 "--dpi", "60", "--quiet"]) == 0
    assert capsys.readouterr().out.startswith(f"wrote {out}: {-(-SNAPSHOTS // 2)} frames")
    head = out.read_bytes()[:12]
    assert head[4:8] == b"ftyp"
    assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == -(-SNAPSHOTS // 2)


@pytest.mark.parametrize("args, words", [
    (["--out", "movie.avi"], ["--out", ".mp4", ".gif"]),
    (["--every", "0"], ["--every", "positive"]),
    (["--lag", str(SNAPSHOTS)], ["--lag", f"{SNAPSHOTS} snapshots"]),
])
def test_bad_options_are_refused_in_one_line(runs, tmp_path, capsys, args, words):
    args = [a if a != "movie.avi" else str(tmp_path / a) for a in args]
    assert main(["movie", str(runs["plain"]), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("edmd movie: error: ")
    assert all(w in err for w in words), err
    assert not list(tmp_path.iterdir())


def test_a_run_without_snapshots_is_refused_naming_the_option(runs, tmp_path, capsys):
    out = tmp_path / "bare.gif"
    assert main(["movie", str(runs["bare"]), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "edmd simulate --snapshot-every N" in err
    assert not out.exists()


def test_rough_disks_are_coloured_by_their_scaled_spin(runs, tmp_path):
    from edmd.analysis.scaled import scaled_velocities
    from edmd.sim.runfile import read_run

    d = _load(runs["rough"])
    assert d["spin"] and set(d["strip"]) == {"translational", "rotational"}
    run = read_run(runs["rough"])
    s = run.snapshots
    v0 = np.sqrt(np.mean(np.sum(run.initial_velocities ** 2, axis=1)))
    expected = scaled_velocities(s.w, s.log_velocity_unit, s.n_col, d["eps"]) / v0
    np.testing.assert_allclose(d["colour"], expected)
    movie = _Movie(d, range(0, SNAPSHOTS, 8), None, 60)
    assert "spin" in movie.label and movie.norm.vmin == -movie.norm.vmax
    out = tmp_path / "rough.gif"
    assert write_movie(runs["rough"], out, every=8, dpi=60) == len(gif_frames(out))


def test_the_colour_is_the_scaled_speed_with_the_runs_own_eps(runs):
    from edmd.analysis.dissipation import dissipation_rate
    from edmd.sim.runfile import read_run

    d = _load(runs["plain"])
    run = read_run(runs["plain"])
    assert d["eps"] == pytest.approx(dissipation_rate(run.log_E))
    s = run.snapshots
    speed = np.hypot(*s.physical_velocities().transpose(2, 0, 1))
    v0 = np.sqrt(np.mean(np.sum(run.initial_velocities ** 2, axis=1)))
    np.testing.assert_allclose(d["colour"], speed * np.exp(d["eps"] * s.n_col / 2)[:, None] / v0)
    # The strip is log E~ / E(0): 0 at the start, log E + eps n.
    assert d["strip"]["total"][0] == 0.0


def test_progress_goes_to_a_stream_or_a_callable(runs, tmp_path, monkeypatch):
    import io

    import edmd.plots.movie as movie

    monkeypatch.setattr(movie, "PROGRESS_EVERY_S", -1.0)  # a line for every frame
    stream, lines = io.StringIO(), []
    write_movie(runs["plain"], tmp_path / "a.gif", every=20, dpi=40, progress=stream)
    write_movie(runs["plain"], tmp_path / "b.gif", every=20, dpi=40, progress=lines.append)
    frames = -(-SNAPSHOTS // 20)
    assert stream.getvalue().splitlines() == lines == [
        f"frame {i} of {frames}" for i in range(1, frames + 1)]
