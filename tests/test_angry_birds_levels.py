"""Angry Birds levels: the Science-Birds-style parser, its errors, the shipped set, the
generator."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from games.angry_birds.generator import STABLE_SECONDS, generate, shipped_level
from games.angry_birds.levels import (
    LEVEL_SETS,
    dumps_level,
    load_level,
    parse_level,
    shipped_level_paths,
    shipped_levels,
)
from games.angry_birds.physics import World
from games.angry_birds.pieces import GROUND_Y, LevelError

# A Science Birds file as the platform writes it: utf-16 declaration, unclosed Camera and
# Slingshot, attribute spelling of the generator.
SCIENCE_BIRDS = """<?xml version="1.0" encoding="utf-16"?>
<Level width ="2">
<Camera x="0" y="2" minWidth="20" maxWidth="30">
<Birds>
<Bird type="BirdRed"/>
<Bird type="BirdBlue"/>
</Birds>
<Slingshot x="-8" y="-2.5">
<GameObjects>
<Block type="RectMedium" material="wood" x="4.0" y="-2.66" rotation="90" />
<Block type="RectMedium" material="wood" x="5.5" y="-2.66" rotation="90" />
<Block type="RectBig" material="ice" x="4.75" y="-1.709" rotation="0" />
<Pig type="BasicSmall" material="" x="4.75" y="-3.27" rotation="0" />
<Pig type="BasicSmall" material="" x="4.75" y="-1.369" rotation="0" />
<TNT type="" x="7" y="-3.224" rotation="0" />
<Platform type="Platform" x="9" y="0" scaleX="2" scaleY="1" />
</GameObjects>
</Level>
"""


def _with(line_old: str, line_new: str) -> str:
    assert line_old in SCIENCE_BIRDS
    return SCIENCE_BIRDS.replace(line_old, line_new)


def test_science_birds_file_parses():
    level = parse_level(SCIENCE_BIRDS, source="sb.xml")
    assert level.birds == ["BirdRed", "BirdBlue"]
    assert level.slingshot == (-8.0, -2.5)
    assert [b.type for b in level.blocks] == ["RectMedium", "RectMedium", "RectBig"]
    assert [b.material for b in level.blocks] == ["wood", "wood", "ice"]
    assert len(level.pigs) == 2 and len(level.tnt) == 1 and len(level.platforms) == 1
    assert level.platforms[0].width == pytest.approx(2 * 0.62)
    assert level.blocks[0].line == 10 and level.pigs[1].line == 14


def test_round_trip_through_xml():
    level = parse_level(SCIENCE_BIRDS, source="sb.xml", name="sb")
    again = parse_level(dumps_level(level), source="again.xml", name="sb")
    assert again.birds == level.birds
    assert [(b.type, b.material) for b in again.blocks] == \
        [(b.type, b.material) for b in level.blocks]
    for a, b in zip(again.blocks + again.pigs, level.blocks + level.pigs, strict=True):
        assert (a.x, a.y) == pytest.approx((b.x, b.y), abs=1e-4)


@pytest.mark.parametrize("text, expected", [
    (_with('type="RectBig" material="ice"', 'type="RectHuge" material="ice"'),
     "sb.xml:12: <Block>: unknown block type 'RectHuge'"),
    (_with('type="RectBig" material="ice"', 'type="RectBig" material="glass"'),
     "sb.xml:12: <Block>: unknown material 'glass'"),
    (_with('x="4.75" y="-1.369"', 'x="40" y="-1.369"'),
     "sb.xml:14: <Pig> at (40.0, -1.369) is outside the world"),
    (_with('x="4.75" y="-3.27"', 'x="4.0" y="-3.27"'),
     "sb.xml:13: <Pig> overlaps <Block> of line 10"),
    (_with('<Bird type="BirdRed"/>\n<Bird type="BirdBlue"/>\n', ''),
     "sb.xml: the level has no birds"),
    (_with('x="7" y="-3.224"', 'x="seven" y="-3.224"'),
     "sb.xml:15: <TNT>: attribute x='seven' is not a number"),
    (_with('x="7" y="-3.224"', 'x="nan" y="-3.224"'),
     "sb.xml:15: <TNT>: attribute x='nan' is not finite"),
    (_with("</GameObjects>", "</GameObject>"), "sb.xml:17: malformed XML: mismatched tag"),
])
def test_level_errors_name_element_and_line(text, expected):
    with pytest.raises(LevelError) as info:
        parse_level(text, source="sb.xml")
    message = str(info.value)
    assert message.startswith(expected), message
    assert "\n" not in message


def test_cli_prints_a_level_error_as_one_line(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text(_with('material="ice"', 'material="glass"'))
    proc = subprocess.run([sys.executable, "-m", "coop_sa.cli", "play", "angry-birds",
                           "--known", "random", "--unknown", "random", "--games", "1",
                           "--level", str(bad)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "unknown material 'glass'" in lines[0] and ":12:" in lines[0]


def test_missing_file_is_a_level_error(tmp_path):
    with pytest.raises(LevelError, match="nope.xml: no such level file"):
        load_level(tmp_path / "nope.xml")


@pytest.mark.parametrize("level_set,count", [("easy", 12), ("competition", 20)])
def test_shipped_sets_have_five_birds_six_pigs(level_set, count):
    paths = shipped_level_paths(level_set)
    assert len(paths) >= count
    for level in shipped_levels(level_set):
        assert len(level.birds) == 5, level.source
        assert len(level.pigs) == 6, level.source


def test_competition_levels_are_built_like_science_birds_levels():
    levels = shipped_levels("competition")
    for level in levels:
        assert 20 <= len(level.blocks) <= 60, level.source
        # most pigs are sheltered: a block lies above them within the structure
        sheltered = sum(any(abs(b.x - p.x) < 1.1 and b.y > p.y for b in level.blocks)
                        for p in level.pigs)
        assert sheltered >= 2, level.source
        assert max(b.y for b in level.blocks) > GROUND_Y + 1.9, level.source  # 2 storeys
    assert sum(bool(level.tnt) for level in levels) >= 5


def test_unknown_level_set_is_a_level_error():
    with pytest.raises(LevelError, match="unknown level set 'hard'"):
        shipped_level_paths("hard")


def test_level_set_picks_shipped_levels_and_the_generator_style():
    from coop_sa.errors import ParameterError
    from games.angry_birds.env import raw_env

    e = raw_env(level_set="competition")
    assert [lv.source for lv in e.levels] == [str(p) for p in shipped_level_paths("competition")]
    generated = raw_env(level_set="competition", generated_levels=2, generator_seed=5)
    assert dumps_level(generated.levels[1]) == dumps_level(
        generate(6, name="generated-6", style="competition"))
    assert len(generated.levels[1].blocks) >= 20
    with pytest.raises(ParameterError, match="unknown level set 'hard'"):
        raw_env(level_set="hard", generated_levels=2)


@pytest.mark.parametrize("level_set", LEVEL_SETS)
def test_shipped_levels_are_at_rest_before_the_first_shot(level_set):
    """Started awake (harder than the game, which starts them asleep), nothing breaks or
    moves for the generator's check time."""
    seconds = STABLE_SECONDS[level_set]
    for level in shipped_levels(level_set):
        world = World(level, asleep=False)
        world.settle(max_time=seconds, min_time=seconds)
        assert world.kills == 0 and world.blocks_destroyed == 0, level.source
        assert world.tnt_exploded == 0, level.source
        scene = world.scene()
        moved = np.abs(scene.blocks[:, 2:4] - np.array([[b.x, b.y] for b in level.blocks]))
        assert moved.max() < 0.05, level.source
        pig_moved = np.abs(scene.pigs[:, 1:3] - np.array([[p.x, p.y] for p in level.pigs]))
        assert pig_moved.max() < 0.05, level.source
        if level.tnt:
            tnt_moved = np.abs(scene.tnt[:, :2] - np.array([[t.x, t.y] for t in level.tnt]))
            assert tnt_moved.max() < 0.05, level.source


def test_generator_is_seeded_and_valid():
    a, b = generate(7), generate(7)
    assert dumps_level(a) == dumps_level(b)
    assert dumps_level(generate(8)) != dumps_level(a)
    for seed in range(4):
        level = generate(seed, pigs=4, birds=3)
        assert len(level.pigs) == 4 and len(level.birds) == 3
        parse_level(dumps_level(level))  # validates, including overlaps


@pytest.mark.parametrize("level_set", LEVEL_SETS)
def test_shipped_levels_are_what_the_generator_makes(level_set):
    for i, path in enumerate(shipped_level_paths(level_set)[:2], start=1):
        assert path.read_text() == dumps_level(shipped_level(level_set, i))
