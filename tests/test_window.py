"""A person in the loop: the pygame window under Xvfb, driven through the X server (xdotool).

Mouse and keys go through the window system, as a real mouse and keyboard do (not SDL's
event queue), so the tests also check the window's pixel -> world mapping."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from coop_sa.cli import main
from coop_sa.recording.reader import read_logs
from tests.display import Person, in_background

pytest.importorskip("pygame")

ROOT = Path(__file__).resolve().parents[1]
LEVEL = str(ROOT / "games/angry_birds/levels/easy/level-01.xml")
SIZE = (640, 360)                      # the Angry Birds frame: 25 x 14.1 world units
SX, SY = SIZE[0] / 25.0, SIZE[1] / 14.1  # pixels per world unit (render.VIEW)
ANGLE_TOL, POWER_TOL = 1.0, 0.02       # one pixel is 0.04 world units of pull


def sling_pixel() -> tuple[int, int]:
    from games.angry_birds.levels import load_level
    from games.angry_birds.render import View

    u, v = View(SIZE).px(*load_level(LEVEL).slingshot)
    return round(u), round(v)


def expected_launch(pull_px: tuple[int, int]) -> tuple[float, float]:
    """What a pull of (right, down) pixels should give, worked out from the frame's scale:
    the bird flies opposite the pull, full power at 3 world units (human.MAX_PULL)."""
    right, down = pull_px
    dx, dy = -right / SX, down / SY         # launch direction, world units (y up)
    return math.degrees(math.atan2(dy, dx)), min(math.hypot(dx, dy) / 3.0, 1.0)


def test_drags_fire_the_shots_they_should_and_closing_the_window_aborts(xdisplay, tmp_path,
                                                                         capsys):
    person = Person(xdisplay)
    sling = sling_pixel()
    pulls = [(-60, 30), (-40, 55), (-70, 10), (-30, 30), (-50, 50), (-45, 20)]

    def script() -> None:
        for right, down in pulls:          # game 1: five birds; game 2: one, then quit
            person.drag(sling, (sling[0] + right, sling[1] + down))
        person.window("your turn")
        person.close()

    thread = in_background(script)
    rc = main(["play", "angry-birds", "--known", "greedy", "--unknown", "human-mouse",
               "--arbiter", "always-unknown", "--games", "3", "--level", LEVEL,
               "--game-arg", "max_shot_time=1.5", "--record", str(tmp_path)])
    thread.join(timeout=30)
    assert thread.error is None, thread.error
    out = capsys.readouterr().out.strip().splitlines()
    assert rc == 0
    assert len(out) == 1 and "window was closed" in out[0] and "aborted" in out[0], out
    episodes = read_logs([tmp_path])
    assert [ep.complete for ep in episodes] == [True, False]
    assert [ep.aborted for ep in episodes] == [False, True]
    shots = [s for ep in episodes for s in ep.operator_steps]
    assert len(shots) == len(pulls)
    for step, pull in zip(shots, pulls, strict=True):
        angle, power = expected_launch(pull)
        assert step["agent"] == "unknown_0"
        assert abs(step["action"][0] - angle) <= ANGLE_TOL, (step["action"], angle)
        assert abs(step["action"][1] - power) <= POWER_TOL, (step["action"], power)
        assert step["decision_s"] > 0.05          # a person's time, measured per decision
    assert episodes[0].header["operators"][1]["policy"] == "human-mouse"

    # the aborted episode is readable and reported, and not counted as finished
    info = subprocess.run([sys.executable, "-m", "coop_sa", "logs", "info", str(tmp_path)],
                          capture_output=True, text=True)
    assert info.returncode == 0 and "2 episode(s) (1 complete)" in info.stdout
    rc = main(["replay", str(tmp_path), "--summary", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert rc == 0 and summary["episodes"] == 2 and summary["complete"] == 1
    assert summary["aborted"] == 1
    assert main(["replay", str(tmp_path), "--verify"]) == 0
    film = tmp_path / "aborted.gif"      # the aborted episode replays as far as it went
    assert main(["replay", str(tmp_path), "--render", str(film), "--episode", "1"]) == 0
    assert "aborted" in capsys.readouterr().out and film.exists()

    # the person's log goes through estimation like any other
    spec = tmp_path / "person.toml"
    assert main(["replay", str(tmp_path), "--estimate", str(spec)]) == 0
    est = json.loads(spec.with_suffix(".estimate.json").read_text())
    assert est["episodes"] == 1 and est["skipped_incomplete"] == 1
    assert est["operators"]["unknown"]["profiles"]["human-mouse"]["transitions"] == 5


def _bar_length(shot: np.ndarray, scene_width: int) -> int:
    """Pixels of the first belief bar in the panel (the first row holding bar colour)."""
    from coop_sa.view.panel import BAR

    panel = shot[:, scene_width:]
    rows = np.flatnonzero((panel == BAR).all(axis=2).any(axis=1))
    assert len(rows), "no belief bar in the panel"
    return int((panel[rows[0] + 2] == BAR).all(axis=1).sum())


def _uav_session(display: str, arbiter_name: str, key: str, tmp_path: Path):
    """One UAV episode with a person at the keys: the person presses ``key`` at their first
    turn and then closes the window; returns (agent, state after, screenshot) per step and
    the log."""
    from coop_sa.errors import SessionAborted
    from coop_sa.play import registry
    from coop_sa.recording.recorder import EpisodeRecorder
    from games.uav.env import raw_env
    from operators.human import HumanKeys
    from operators.uav import UAVAuto

    env = raw_env(render_mode="human", fps=30)
    arbiter = registry.build("arbiters", arbiter_name, {"sims": 100} if "pomcp" in
                             arbiter_name else {}, {})
    person = Person(display)
    shots: list[tuple[str, str, np.ndarray]] = []

    class Screenshots:       # a subscriber: what the window shows after every step
        def on_step(self, step) -> None:
            shots.append((step.agent, step.state_after, env.live_view().window.screenshot()))

    def script() -> None:
        person.key(key)
        person.window("coop-sa")           # the step's animation plays, the arbiter chooses
        time.sleep(3.0)                    # again; then the person quits
        person.close()

    thread = in_background(script)
    recorder = EpisodeRecorder(directory=tmp_path, game="uav", per="episode")
    with pytest.raises(SessionAborted):
        recorder.run_episode(env, arbiter, {"human_0": HumanKeys(), "auto_0": UAVAuto()},
                             seed=0, subscribers=[Screenshots()])
    env.close()
    thread.join(timeout=30)
    assert thread.error is None, thread.error
    human = [k for k, (agent, _, _) in enumerate(shots) if agent == "human_0"]
    assert human, "the arbiter never gave the person control"
    return shots, human[0], read_logs([tmp_path])[0]


def test_a_key_press_moves_the_uav(xdisplay, tmp_path):
    from games.uav.env import raw_env

    shots, k, ep = _uav_session(xdisplay, "uav-always-human", "Right", tmp_path)
    assert shots[k][1] == "r0c1|0000"              # the UAV is one cell east of W1
    cell = raw_env.FRAME_CELL_PX
    before, after = shots[k - 1][2], shots[k][2]
    uav = (220, 40, 40)
    assert tuple(before[cell // 2, cell // 2]) == uav               # drawn on W1 ...
    assert tuple(after[cell // 2, cell + cell // 2]) == uav         # ... then one cell east
    assert tuple(after[cell // 2, cell // 2]) != uav
    assert ep.aborted and ep.steps[k]["agent"] == "human_0" and ep.steps[k]["action"] == 1


def test_the_panel_shows_the_belief_change_after_the_persons_step(xdisplay, tmp_path):
    from games.uav.env import raw_env

    # b0 = normal. At W1 the model's human takes a photo; after any human step the belief in
    # "normal" drops (fatigue may have set in), and the panel's first bar with it.
    shots, k, ep = _uav_session(xdisplay, "uav-pomcp", "space", tmp_path)
    assert ep.steps[k]["action"] == 4
    width = 4 * raw_env.FRAME_CELL_PX
    normal_before = ep.beliefs[0]["belief"]
    normal_after = [b for b in ep.beliefs if b["step"] == k][0]["belief"]
    first = next(iter(normal_before))
    assert normal_after[first] < normal_before[first]
    # the window shows it from the next frame on (the arbiter's next choice)
    assert _bar_length(shots[k + 1][2], width) < _bar_length(shots[k - 1][2], width)


def test_a_screenshot_of_the_window_shows_the_level(xdisplay):
    from games.angry_birds.env import raw_env
    from games.angry_birds.pieces import GROUND_Y
    from games.angry_birds.render import GROUND, PIG, SLING, View

    env = raw_env(level=LEVEL, render_mode="human")
    env.reset(seed=0)
    shot = env.live_view().window.screenshot()
    env.close()
    assert shot.shape[1] > SIZE[0]                    # the scene and the side panel
    view = View(SIZE)
    sx, sy = env.level.slingshot
    u, v = view.px(sx, (sy + GROUND_Y) / 2)           # half-way up the slingshot's post
    assert tuple(shot[round(v), round(u)]) == SLING
    pig = env.scene.pigs[0]
    u, v = view.px(pig[1], pig[2])                    # a pig's centre
    assert tuple(shot[round(v), round(u)]) == PIG
    u, v = view.px(0.0, GROUND_Y - 0.3)               # just below the ground line
    assert tuple(shot[round(v), round(u)]) == GROUND


@pytest.mark.parametrize("game", ["uav", "angry-birds"])
def test_render_test_passes_in_every_mode(xdisplay, game):
    """PettingZoo's ``render_test`` over every render mode, with checks of our own on what
    it renders: every image shows something (not one flat colour), every text is not empty,
    and each mode the game declares was rendered at least once."""
    from pettingzoo.test import render_test

    seen = {"rgb_array": 0, "ansi": 0}

    def image(frame):
        seen["rgb_array"] += 1
        return bool((frame != frame[0, 0]).any())

    def text(frame):
        seen["ansi"] += 1
        return bool(frame.strip())

    checks = {"rgb_array": image, "ansi": text}
    if game == "uav":
        from games.uav.env import env as make

        render_test(lambda render_mode: make(render_mode=render_mode, fps=60), checks)
        assert seen["rgb_array"] > 0 and seen["ansi"] > 0
    else:
        from games.angry_birds.env import env as make

        render_test(lambda render_mode: make(render_mode=render_mode, level=LEVEL, fps=60,
                                             max_shot_time=1.0), checks)
        assert seen["rgb_array"] > 0


def test_no_display_is_one_line_saying_how(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
    rc = main(["play", "uav", "--op", "human_0=human-keys", "--op", "auto_0=uav-auto",
               "--arbiter", "uav-pomcp", "--no-record"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "xvfb-run" in err[0], err


def test_a_person_operator_without_the_window_is_a_clear_error():
    from coop_sa.errors import ParameterError
    from coop_sa.play.episode import run_episode
    from games.uav.env import raw_env
    from operators.human import HumanKeys
    from operators.uav import UAVAuto
    from planners.baselines import AlternateArbiter

    with pytest.raises(ParameterError, match="needs the game's window"):
        run_episode(raw_env(), AlternateArbiter(), {"human_0": HumanKeys(), "auto_0": UAVAuto()},
                    seed=0)
