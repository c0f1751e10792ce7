"""The Angry Birds level set is chosen the same way everywhere: ``--level-set`` (or the game
argument ``level_set``) in ``play``, ``reproduce``, ``train`` and the speed benchmark, with the
names and the two defaults defined once in ``games/angry_birds/levels.py`` and read by the
command line through the registry, only when needed."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from coop_sa.cli import build_parser, main
from games.angry_birds import levels

ROOT = Path(__file__).resolve().parents[1]


def test_building_the_command_line_loads_no_game():
    code = ("import sys; from coop_sa.cli import build_parser; build_parser(); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('games', 'planners', 'operators')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("argv", [["reproduce", "angry-birds"], ["train", "angry-birds"]])
def test_reproduce_and_train_offer_the_game_sets_and_default(argv, capsys):
    args = build_parser().parse_args(argv)
    assert str(args.level_set) == levels.EXPERIMENT_LEVEL_SET == "competition"
    assert list(args.level_set.value) != []
    chosen = build_parser().parse_args([*argv, "--level-set", "easy"])
    assert chosen.level_set == "easy"
    with pytest.raises(SystemExit) as stop:
        build_parser().parse_args([*argv, "--level-set", "hard"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'hard'" in err
    assert all(repr(name) in err for name in levels.LEVEL_SETS)
    with pytest.raises(SystemExit):
        build_parser().parse_args([*argv, "--help"])
    assert f"one of {', '.join(levels.LEVEL_SETS)}" in " ".join(capsys.readouterr().out.split())


def test_play_level_set_is_the_game_argument(capsys):
    base = ["play", "angry-birds", "--known", "known", "--unknown", "random", "--arbiter",
            "always-known", "--games", "1", "--no-record", "--no-progress", "--json"]
    sources = {}
    for extra in ([], ["--level-set", "competition"], ["--game-arg", "level_set=competition"]):
        assert main(base + extra) == 0
        sources[" ".join(extra)] = json.loads(capsys.readouterr().out)["rewards"]
    # the same seed on the same set plays the same game, however the set was named
    assert sources["--level-set competition"] == sources["--game-arg level_set=competition"]
    assert main(base + ["--level-set", "hard"]) == 2
    err = capsys.readouterr().err
    assert "unknown level set 'hard'" in err and "easy, competition" in err


def test_the_defaults_are_the_levels_module_s():
    from games.angry_birds import experiment
    from games.angry_birds.env import raw_env
    from operators import angry_birds_learned

    assert levels.DEFAULT_LEVEL_SET == "easy"
    assert [lv.source for lv in raw_env().levels] == \
        [str(p) for p in levels.shipped_level_paths(levels.DEFAULT_LEVEL_SET)]
    assert experiment.DEFAULT_LEVEL_SET == levels.EXPERIMENT_LEVEL_SET
    assert angry_birds_learned.DEFAULT_LEVEL_SET == levels.EXPERIMENT_LEVEL_SET
    assert experiment.LEVEL_SETS == angry_birds_learned.LEVEL_SETS == levels.LEVEL_SETS
    bench = [sys.executable, str(ROOT / "benchmarks" / "angry_birds_speed.py")]
    helped = subprocess.run([*bench, "--help"], capture_output=True, text=True, cwd=ROOT,
                            env={"PYTHONPATH": str(ROOT)})
    assert f"shipped level set ({levels.EXPERIMENT_LEVEL_SET})" in helped.stdout
    bad = subprocess.run([*bench, "--level-set", "hard"], capture_output=True, text=True,
                         cwd=ROOT, env={"PYTHONPATH": str(ROOT)})
    assert bad.returncode == 2 and "'easy', 'competition'" in bad.stderr
