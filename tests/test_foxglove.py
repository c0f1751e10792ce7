"""``--foxglove`` channels validate against Foxglove's official JSON schemas.

The official schemas come from Foxglove's own package ``@foxglove/schemas`` (npm), which
``make test`` fetches and dumps to ``.venv/foxglove-schemas/NAME.json``."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import make_reader

from coop_sa.cli import main

ROOT = Path(__file__).resolve().parents[1]
OFFICIAL = ROOT / ".venv" / "foxglove-schemas"
LEVEL = str(ROOT / "games/angry_birds/levels/easy/level-01.xml")


def official(name: str) -> dict:
    path = OFFICIAL / f"{name}.json"
    if not path.exists():
        pytest.fail(f"{path} is missing: `make test` fetches Foxglove's published schemas")
    return json.loads(path.read_text())


def foxglove_messages(folder: Path) -> list[tuple[str, str, str, dict]]:
    """(topic, schema name, schema encoding, message) of every Foxglove channel message, read
    as Foxglove reads the file (the mcap library, not coop-sa's reader)."""
    out = []
    for path in sorted(folder.rglob("*.mcap")):
        with open(path, "rb") as f:
            for schema, channel, message in make_reader(f).iter_messages(
                    topics=["/foxglove/scene", "/foxglove/belief"]):
                out.append((channel.topic, schema.name, schema.encoding,
                            json.loads(message.data)))
    return out


@pytest.mark.parametrize("game", ["uav", "angry-birds"])
def test_foxglove_channels_validate_against_the_official_schemas(game, tmp_path):
    args = (["uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto", "--arbiter",
             "uav-pomcp", "--arbiter-arg", "sims=50"] if game == "uav" else
            ["angry-birds", "--known", "known", "--unknown", "greedy", "--level", LEVEL])
    assert main(["play", *args, "--games", "1", "--record", str(tmp_path), "--foxglove",
                 "--no-progress"]) == 0
    messages = foxglove_messages(tmp_path)
    scenes = [m for t, _, _, m in messages if t == "/foxglove/scene"]
    assert {(t, n, e) for t, n, e, _ in messages if t == "/foxglove/scene"} == {
        ("/foxglove/scene", "foxglove.SceneUpdate", "jsonschema")}
    validator = jsonschema.Draft202012Validator(official("SceneUpdate"))
    for msg in scenes:
        validator.validate(msg)
    from coop_sa.recording.reader import read_logs

    ep = read_logs([tmp_path])[0]
    assert len(scenes) == len(ep.operator_steps) + 1       # the start, then every step
    first = scenes[0]["entities"][0]
    if game == "uav":
        assert len(first["cubes"]) == 16 and len(first["spheres"]) == 1   # 4x4 grid, the UAV
        beliefs = [m for t, _, _, m in messages if t == "/foxglove/belief"]
        assert len(beliefs) == len(ep.beliefs)
        for msg, rec in zip(beliefs, ep.beliefs, strict=True):
            assert sorted(msg["p"].values()) == sorted(rec["belief"].values())
            jsonschema.validate(msg["timestamp"], official("Timestamp"))
    else:
        from games.angry_birds.levels import load_level

        assert len(first["spheres"]) >= len(load_level(LEVEL).pigs)  # pigs are spheres
        assert len(first["cubes"]) > 10                            # blocks, ground, sling


def test_the_shipped_schema_is_foxglove_s_own():
    from coop_sa.recording.foxglove import scene_schema

    assert scene_schema() == official("SceneUpdate")
