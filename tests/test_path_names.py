"""Names that become paths stay where the user put them (issue 21): a tournament whose
``name`` is absolute, holds ``..`` or a separator is refused with one line, and a run that
records into a shared folder writes nothing outside it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from coop_sa.cli import main
from coop_sa.errors import ParameterError, SpecError
from coop_sa.limits import check_name, safe_name
from coop_sa.tournament import load_config

FX = "tests.tournament_fixture"


def config(name_line: str) -> str:
    return (f'{name_line}\ngame = "{FX}:env"\n[operators]\nhuman_0 = "{FX}:Careful"\n'
            f'robot_0 = "{FX}:Careful"\n[arbiters]\n'
            'robot = { name = "planners.baselines:AlwaysArbiter", index = 1 }\n'
            '[run]\nepisodes = 3\n')


@pytest.mark.parametrize("name", ["../escape", "/tmp/abs", "a/b", "a\\b", "..", ".hidden",
                                  "", "semi;colon", "sp ace", "x" * 101, "new\nline"])
def test_unsafe_names_are_refused(name):
    with pytest.raises(ParameterError, match="cannot be used in a file name"):
        check_name(name, "name")


@pytest.mark.parametrize("name", ["uav-figure6", "a", "run_1.2", "X" * 100])
def test_safe_names_pass(name):
    assert check_name(name, "name") == name


def test_a_default_name_from_a_file_stem_is_made_safe():
    assert safe_name("my config (v2)") == "my-config-v2-"
    assert check_name(safe_name("../..//"), "name")


def _tree(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


@pytest.mark.parametrize("name", ["../outside", "/tmp/coop-sa-abs-name"])
def test_a_tournament_named_outside_is_refused_and_writes_nothing(tmp_path, capsys, name):
    path = tmp_path / "t.toml"
    path.write_text(config(f'name = "{name}"'))
    with pytest.raises(SpecError, match="'name'"):
        load_config(path)
    before = _tree(tmp_path)
    code = main(["tournament", str(path), "--out", str(tmp_path / "out"),
                 "--record", str(tmp_path / "shared"), "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "cannot be used in a file name" in err[0]
    assert _tree(tmp_path) == before
    assert not Path("/tmp/coop-sa-abs-name").exists()


def test_a_good_run_writes_only_inside_its_folders(tmp_path, monkeypatch, capsys):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    (work / "t.toml").write_text(config('name = "fine"'))
    outside = _tree(tmp_path)
    assert main(["tournament", "t.toml", "--out", "out", "--record", "shared",
                 "--workers", "1", "--no-progress"]) == 0
    capsys.readouterr()
    new = _tree(tmp_path) - outside
    assert new and all(p.startswith(("work/out", "work/shared")) for p in new), new
    recordings = [p for p in new if p.endswith(".mcap")]
    assert recordings and all(p.startswith("work/shared/tournament-fine-") for p in recordings)
    assert os.listdir(tmp_path) == ["work"]
