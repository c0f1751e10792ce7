"""Numbers a user types are refused with one line when they are not finite, not of the right
kind, or past a documented bound (issue 21): NaN and infinities in --param and KEY=VALUE
flags, booleans and huge values for n_f, a fractional operator index."""

from __future__ import annotations

import pytest

from coop_sa.cli import main

UAV = ["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto", "--games", "1",
       "--no-record", "--no-progress"]


@pytest.mark.parametrize("argv, words", [
    (["solve", "simple", "--param", "fail_reward=nan", "--json"], "not a finite number"),
    (["solve", "simple", "--param", "fail_reward=-inf"], "not a finite number"),
    (["spec", "uav", "--param", "n_f=inf"], "not a finite number"),
    ([*UAV, "--arbiter", "uav-always-human", "--game-arg", "n_f=NaN"], "must be finite"),
    ([*UAV, "--arbiter", "uav-always-human", "--game-arg", "n_f=Infinity"], "must be finite"),
    ([*UAV, "--arbiter", "uav-always-human", "--game-arg", "n_f=true"], "n_f must be a number"),
    ([*UAV, "--arbiter", "uav-always-human", "--game-arg", "n_f=1e9"], "(0, 1000]"),
    ([*UAV, "--arbiter", "uav-pomcp", "--arbiter-arg", "c=NaN"], "must be finite"),
    ([*UAV, "--arbiter", "planners.baselines:AlwaysArbiter", "--arbiter-arg", "index=1.5"],
     "integer >= 0"),
])
def test_one_line_and_exit_2(argv, words, capsys):
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("coop-sa: error:") and words in err[0], err
    assert "NaN" not in captured.out
