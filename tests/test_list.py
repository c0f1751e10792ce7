"""``coop-sa list``: every registered name with its description and options; a broken plugin
is one line, not the end of the listing."""

from __future__ import annotations

import inspect
import re
import tomllib
from importlib.metadata import EntryPoint
from pathlib import Path

import pytest

from coop_sa.cli import main
from coop_sa.play import registry

ROOT = Path(__file__).resolve().parents[1]
ENTRY_POINTS = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["entry-points"]


def listing(capsys, *group) -> dict[str, tuple[str, str | None]]:
    """name -> (description, options) from the printed listing of one group."""
    assert main(["list", *group]) == 0
    lines = capsys.readouterr().out.splitlines()
    out, last = {}, None
    for line in lines[1:]:
        m = re.match(r"  (\S+)\s+(.*)$", line)
        if line.strip().startswith("options: "):
            out[last] = (out[last][0], line.strip()[len("options: "):])
        elif m:
            last = m.group(1)
            out[last] = (m.group(2), None)
    return out


@pytest.mark.parametrize("group", ["arbiters", "operators", "games"])
def test_every_entry_point_is_listed_with_a_description(group, capsys):
    listed = listing(capsys, group)
    own = set(ENTRY_POINTS[f"coop_sa.{group}"])
    assert own <= set(listed)
    for name in own:
        description, options = listed[name]
        assert description and not description.startswith("error"), name
        assert options is not None, name


def test_options_are_the_factory_keywords_with_defaults(capsys):
    from operators.angry_birds import GreedyPlayer

    listed = listing(capsys, "operators")
    params = inspect.signature(GreedyPlayer).parameters.values()
    assert listed["greedy"][1] == ", ".join(f"{p.name}={p.default!r}" for p in params)
    assert listed["model-operator"][1] == "none"
    # a game whose factory only passes **kwargs on shows its raw_env's options
    games = listing(capsys, "games")
    assert "level_set='easy'" in games["angry-birds"][1]
    assert games["angry-birds"][0] == "Angry Birds as a shared-autonomy PettingZoo AEC game."
    arbiters = listing(capsys, "arbiters")
    assert "game_params" not in arbiters["uav-pomcp"][1] and "sims=300" in arbiters["uav-pomcp"][1]


def test_all_groups_by_default(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for group in registry.GROUPS:
        assert re.search(rf"^{group}:$", out, flags=re.M), group
    # modules (planners, experiments, ...) have a description and no options line
    assert "Figure 6" in out


def test_a_broken_plugin_is_one_line(monkeypatch, capsys):
    real = registry._entries

    def entries(group):
        found = dict(real(group))
        if group == "arbiters":
            found["broken"] = (EntryPoint("broken", "no_such_module_xyz:Arbiter",
                                          "coop_sa.arbiters"), False)
            found["crashing"] = (EntryPoint("crashing", "tests.test_list:_crash",
                                            "coop_sa.arbiters"), False)
        return found

    monkeypatch.setattr(registry, "_entries", entries)
    listed = listing(capsys, "arbiters")
    assert listed["broken"][0].startswith("error: entry point 'broken' of coop_sa.arbiters "
                                          "failed")
    assert listed["broken"][1] is None
    assert listed["crashing"][0].startswith("error:")
    assert listed["random"][0] == "Picks an allowed operator uniformly at random."
    assert len(listed) == len(real("arbiters")) + 2


def test_an_unknown_group_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["list", "widgets"])
    assert stop.value.code == 2


def __getattr__(name):   # the "crashing" entry point above: loading it raises
    if name == "_crash":
        raise RuntimeError("a plugin that fails on load")
    raise AttributeError(name)
