"""Policy folders open without running code (issue 21): a crafted pickle is refused with one
line and its payload never runs; the old pickled format is refused with the way to convert
it; conversion keeps the network exactly; the shipped policy is in the safe format."""

from __future__ import annotations

import json
import os
import pickle
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("torch")
pytest.importorskip("sb3_contrib")

import torch  # noqa: E402

from coop_sa.cli import main  # noqa: E402
from coop_sa.errors import ParameterError  # noqa: E402
from games.uav.arbiters import LEARNED_POLICY  # noqa: E402
from planners.learned_arbiter import GreedyNet, LearnedArbiter  # noqa: E402
from planners.policy_files import FORMAT, load_policy, policy_class  # noqa: E402


class Payload:
    """Unpickling this writes a marker file: what a malicious policy.pt would do."""

    def __init__(self, marker: str):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _folder(tmp_path: Path, name: str) -> Path:
    folder = tmp_path / name
    shutil.copytree(LEARNED_POLICY, folder, ignore=shutil.ignore_patterns("__*"))
    return folder


def _crafted(path: Path, marker: Path, as_zip: bool) -> None:
    if as_zip:   # torch.save's zip layout with the payload inside data.pkl
        torch.save({"state_dict": Payload(str(marker))}, str(path))
        with zipfile.ZipFile(path) as z:
            assert any(n.endswith("data.pkl") for n in z.namelist())
    else:        # a raw pickle
        path.write_bytes(pickle.dumps(Payload(str(marker))))


@pytest.mark.parametrize("as_zip", [True, False], ids=["zip", "raw-pickle"])
def test_a_crafted_policy_file_runs_nothing(tmp_path, capsys, as_zip):
    folder, marker = _folder(tmp_path, "evil"), tmp_path / "PWNED"
    _crafted(folder / "policy.pt", marker, as_zip)
    assert not marker.exists()
    with pytest.raises(ParameterError, match="not a weights-only file"):
        LearnedArbiter(path=str(folder))
    code = main(["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
                 "--arbiter", "learned-arbiter", "--arbiter-arg", f"path={folder}",
                 "--games", "1", "--no-record", "--no-progress"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "train-arbiter --convert" in err[0]
    assert not marker.exists()


def test_the_shipped_policy_is_weights_and_json():
    meta = json.loads((LEARNED_POLICY / "arbiter.json").read_text())
    assert meta["format"] == FORMAT and meta["network"]["n_actions"] == 2
    weights = torch.load(str(LEARNED_POLICY / "policy.pt"), weights_only=True)
    assert all(isinstance(v, torch.Tensor) for v in weights.values())


def _old_format(folder: Path) -> object:
    """Write ``folder``'s policy the way coop-sa did before (SB3's policy.save pickle)."""
    policy, meta = load_policy(str(folder), 0.0)
    policy.save(str(folder / "policy.pt"))
    old = {k: v for k, v in meta.items() if k not in ("format", "network")}
    (folder / "arbiter.json").write_text(json.dumps(old))
    return policy


def test_the_old_format_is_refused_then_converted_exactly(tmp_path, capsys):
    folder = _folder(tmp_path, "old")
    policy = _old_format(folder)
    with pytest.raises(ParameterError, match="older format.*--convert"):
        LearnedArbiter(path=str(folder))
    assert main(["train-arbiter", "--convert", str(folder)]) == 0
    assert "converted" in capsys.readouterr().out
    assert (folder / "policy.pt.old").exists()
    converted, meta = load_policy(str(folder), (folder / "policy.pt").stat().st_mtime)
    obs = np.random.default_rng(0).random((50, 30), dtype=np.float32)
    np.testing.assert_array_equal(GreedyNet(policy, "recurrent-ppo").sequence(obs),
                                  GreedyNet(converted, "recurrent-ppo").sequence(obs))
    assert isinstance(converted, policy_class(meta["algo"]))


def test_weights_that_do_not_fit_the_network_are_one_line(tmp_path):
    folder = _folder(tmp_path, "bad")
    meta = json.loads((folder / "arbiter.json").read_text())
    meta["network"]["n_actions"] = 3
    (folder / "arbiter.json").write_text(json.dumps(meta))
    with pytest.raises(ParameterError, match="cannot load the recurrent-ppo policy"):
        LearnedArbiter(path=str(folder))
