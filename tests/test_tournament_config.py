"""Tournament configs: the cells they define, and a clear error for every kind of bad config."""

from __future__ import annotations

import copy

import pytest

from coop_sa.errors import CoopSAError, PluginError, SpecError
from coop_sa.tournament import load_config

FX = "tests.tournament_fixture"
ALWAYS = "planners.baselines:AlwaysArbiter"


def base() -> dict:
    return {
        "name": "t",
        "game": f"{FX}:env",
        "game_params": {"robot": 0.6},
        "sweep": {"k": [1, 2, 3]},
        "operators": {"human_0": {"name": [f"{FX}:Careful", f"{FX}:Sloppy"]},
                      "robot_0": f"{FX}:Careful"},
        "arbiters": {"human": {"name": ALWAYS, "index": 0},
                     "robot": {"name": ALWAYS, "index": 1}},
        "run": {"episodes": 7, "seed": 100, "metric": "failures", "baseline": "robot"},
    }


def with_(path: str, value) -> dict:
    """The base config with one entry replaced (``a.b`` paths; value None deletes)."""
    cfg = copy.deepcopy(base())
    *parents, last = path.split(".")
    table = cfg
    for p in parents:
        table = table[p]
    if value is None:
        del table[last]
    else:
        table[last] = value
    return cfg


def test_cells_are_the_product_of_sweep_and_operator_identities():
    cfg = load_config(base())
    cells = cfg.cells()
    assert cfg.cell_keys == ["k", "human_0"]
    assert len(cells) == 6
    assert cells[0] == {"k": 1, "human_0": f"{FX}:Careful"}
    assert cells[1] == {"k": 1, "human_0": f"{FX}:Sloppy"}
    assert cells[-1] == {"k": 3, "human_0": f"{FX}:Sloppy"}
    assert cfg.cell_game_params(cells[2]) == {"robot": 0.6, "k": 2}
    ops = cfg.cell_operators(cells[1])
    assert ops["human_0"].name == f"{FX}:Sloppy" and ops["robot_0"].name == f"{FX}:Careful"
    assert list(cfg.seeds) == list(range(100, 107))
    assert cfg.arbiters["human"].kwargs == {"index": 0}
    assert cfg.baseline == "robot" and cfg.metric == "failures"


def test_defaults_and_toml_file(tmp_path):
    path = tmp_path / "mini.toml"
    path.write_text(f'game = "{FX}:env"\n'
                    f'[operators]\nhuman_0 = "{FX}:Careful"\nrobot_0 = "{FX}:Careful"\n'
                    f'[arbiters]\nfirst = {{ name = "{ALWAYS}" }}\n'
                    f'second = {{ name = "{ALWAYS}", index = 1 }}\n')
    cfg = load_config(path)
    assert cfg.name == "mini"                       # the file's stem
    assert cfg.cells() == [{}]                      # no sweep: one cell
    assert cfg.episodes == 100 and cfg.seed == 0 and cfg.metric == "return"
    assert cfg.baseline == "first"                  # the first arbiter
    assert cfg.with_episodes(5).episodes == 5


def test_fingerprint_ignores_episode_count_only():
    a = load_config(base())
    assert a.fingerprint() == load_config(with_("run.episodes", 99)).fingerprint()
    assert a.fingerprint() == load_config(with_("run.baseline", "human")).fingerprint()
    assert a.fingerprint() != load_config(with_("sweep.k", [1, 2])).fingerprint()
    assert a.fingerprint() != load_config(with_("arbiters.human.index", 1)).fingerprint()
    assert a.fingerprint() != load_config(with_("run.seed", 1)).fingerprint()


@pytest.mark.parametrize("path, value, error, words", [
    ("colour", "red", SpecError, ["unknown key", "colour"]),
    ("run.repeats", 3, SpecError, ["[run]", "repeats"]),
    ("game", "no-such-game", PluginError, ["game", "no-such-game"]),
    ("game", None, SpecError, ["missing 'game'"]),
    ("arbiters.human", {"name": "no-such-arbiter"}, PluginError, ["human", "no-such-arbiter"]),
    ("arbiters.human", {"index": 0}, SpecError, ["human", "missing 'name'"]),
    ("arbiters.human", {"name": [ALWAYS, ALWAYS]}, SpecError, ["human", "one string"]),
    ("arbiters", {}, SpecError, ["[arbiters] is empty"]),
    ("operators.robot_0", "nobody", PluginError, ["robot_0", "nobody"]),
    ("operators.human_0", {"name": []}, SpecError, ["human_0", "empty sweep"]),
    ("operators.human_0", {"name": [f"{FX}:Careful", "ghost"]}, PluginError, ["ghost"]),
    ("sweep.k", [], SpecError, ["k", "empty sweep"]),
    ("sweep.k", 2, SpecError, ["k", "must be a list", "[game_params]"]),
    ("sweep.k", [1, 1], SpecError, ["k", "repeated"]),
    ("sweep.mean", [1, 2], SpecError, ["mean", "reserved"]),
    ("sweep.human_0", [1, 2], SpecError, ["human_0", "both"]),
    ("run.baseline", "oracle", SpecError, ["baseline", "oracle", "not among"]),
    ("run.episodes", 0, SpecError, ["episodes", ">= 1"]),
    ("run.episodes", 2.5, SpecError, ["episodes", "integer"]),
    ("run.seed", -1, SpecError, ["seed"]),
    ("run.metric", "", SpecError, ["metric"]),
    ("game_params", [1], SpecError, ["[game_params]", "table"]),
])
def test_bad_config_names_the_problem(path, value, error, words):
    with pytest.raises(error) as info:
        load_config(with_(path, value))
    message = str(info.value)
    assert isinstance(info.value, CoopSAError)
    for word in words:
        assert word in message, (word, message)


def test_bad_toml_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("game = \n")
    with pytest.raises(SpecError, match="bad.toml: not valid TOML"):
        load_config(bad)
    with pytest.raises(SpecError, match="no such tournament config"):
        load_config(tmp_path / "absent.toml")
