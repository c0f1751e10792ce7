"""Watching recorded episodes: ``replay --render`` and ``play --render`` films (no display)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from coop_sa.cli import main

ROOT = Path(__file__).resolve().parents[1]
LEVEL = str(ROOT / "games/angry_birds/levels/easy/level-01.xml")


def gif_frames(path: Path) -> list[np.ndarray]:
    with Image.open(path) as im:
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB")))
    return frames


def bird_pixels(frame: np.ndarray, x_from: int) -> int:
    """Pixels of the bird's red (render.BIRD, up to GIF palette rounding) right of x_from in
    the scene part of the frame."""
    from games.angry_birds.render import BIRD

    scene = frame[:, x_from:640].astype(int)
    return int((np.abs(scene - np.array(BIRD)).sum(axis=2) < 40).sum())


def record_uav(tmp_path: Path) -> Path:
    """One recorded UAV episode (random arbiter, model policies); its log folder."""
    logs = tmp_path / "logs"
    assert main(["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
                 "--arbiter", "uav-random", "--games", "1", "--record", str(logs),
                 "--no-progress"]) == 0
    return logs


@pytest.mark.slow   # a whole game: five shots simulated twice and some 150 frames drawn
def test_replay_render_films_a_whole_angry_birds_game_with_the_bird_in_flight(tmp_path, capsys):
    from games.angry_birds.levels import load_level
    from games.angry_birds.render import View

    logs = tmp_path / "logs"
    assert main(["play", "angry-birds", "--known", "known", "--unknown", "greedy", "--games",
                 "1", "--level", LEVEL, "--record", str(logs), "--no-progress"]) == 0
    out = tmp_path / "game.gif"
    assert main(["replay", str(logs), "--render", str(out), "--fps", "10"]) == 0
    assert "wrote" in capsys.readouterr().out
    frames = gif_frames(out)
    assert len(frames) >= 100
    sling_x = round(View().px(*load_level(LEVEL).slingshot)[0])
    in_flight = [k for k, f in enumerate(frames) if bird_pixels(f, sling_x + 30) > 20]
    assert len(in_flight) >= 10            # the bird is seen away from the slingshot
    assert bird_pixels(frames[0], sling_x + 30) == 0


def test_replay_render_films_every_uav_step_and_consecutive_frames_differ(tmp_path, capsys):
    from coop_sa.recording.reader import read_logs

    logs = record_uav(tmp_path)
    out = tmp_path / "uav.gif"
    assert main(["replay", str(logs), "--render", str(out), "--fps", "8"]) == 0
    frames = gif_frames(out)
    steps = len(read_logs([logs])[0].operator_steps)
    assert len(frames) >= steps + 1
    for a, b in zip(frames, frames[1:], strict=False):
        assert not np.array_equal(a, b)


def test_play_render_films_the_first_episode_as_replay_does(tmp_path, capsys):
    out = tmp_path / "first.gif"
    assert main(["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
                 "--arbiter", "uav-random", "--games", "2", "--render", str(out), "--fps", "8",
                 "--record", str(tmp_path / "logs"), "--no-progress"]) == 0
    assert main(["replay", str(tmp_path / "logs"), "--render", str(tmp_path / "again.gif"),
                 "--fps", "8"]) == 0
    played, replayed = gif_frames(out), gif_frames(tmp_path / "again.gif")
    assert len(played) == len(replayed)
    assert all(np.array_equal(a, b) for a, b in zip(played, replayed, strict=True))


def test_render_errors_are_one_line(tmp_path, capsys):
    logs = record_uav(tmp_path)
    capsys.readouterr()
    assert main(["replay", str(logs), "--render", str(tmp_path / "x.avi")]) == 2
    assert main(["replay", str(logs), "--render", str(tmp_path / "x.gif"), "--episode",
                 "3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and ".gif or .mp4" in err[0] and "episodes 0..0" in err[1]


def test_mp4_film(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v2 as imageio

    logs = record_uav(tmp_path)
    out = tmp_path / "uav.mp4"
    assert main(["replay", str(logs), "--render", str(out), "--fps", "8"]) == 0
    reader = imageio.get_reader(out)
    n = sum(1 for _ in reader)
    reader.close()
    assert n > 10


def test_a_game_without_a_scene_is_one_line_saying_it_cannot_be_filmed(tmp_path, capsys):
    """The model game draws no scene (no contract Scene): replay --render and play --render
    say so in one line each, exit status 2, and write nothing."""
    logs = tmp_path / "logs"
    model = ["model", "--op", "human_0=model-operator", "--op", "robot_0=model-operator",
             "--games", "1", "--no-progress"]
    assert main(["play", *model, "--record", str(logs)]) == 0
    capsys.readouterr()
    assert main(["replay", str(logs), "--render", str(tmp_path / "x.gif")]) == 2
    assert main(["play", *model, "--render", str(tmp_path / "y.gif"), "--no-record"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2, err
    assert all("game 'model' cannot be filmed: it draws no scene" in line for line in err)
    assert "scene_frame" in err[0] and "Traceback" not in "\n".join(err)
    assert not (tmp_path / "x.gif").exists() and not (tmp_path / "y.gif").exists()
