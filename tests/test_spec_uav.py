"""``coop-sa spec uav`` prints the UAV model as an editable spec: it reads back to the same
SA-MOMDP the game's model-based arbiters plan on, and it is a template for estimates."""

from __future__ import annotations

import json

import numpy as np
import pytest

from coop_sa.cli import main
from coop_sa.formalism.spec import load_spec
from games.uav.model import UAVParams, build_system


def test_spec_uav_round_trips_to_the_built_in_model(tmp_path, capsys):
    assert main(["spec", "uav", "--game-arg", "n_f=8", "--game-arg", "recovery=0.1"]) == 0
    path = tmp_path / "uav.toml"
    path.write_text(capsys.readouterr().out)
    system = load_spec(path)
    truth = build_system(UAVParams(n_f=8, recovery=0.1), reachable=True)
    assert system.env_states == truth.env_states
    a, b = system.to_momdp(), truth.to_momdp()
    for field in ("ptr", "next_x", "next_h", "prob", "reward", "terminal", "b0"):
        np.testing.assert_allclose(getattr(a, field), getattr(b, field), atol=1e-12)
    human = system.operator("human")
    assert human.profiles == ("normal", "fatigued") and human.hidden
    assert human.active_profile[0, 0, 1] == pytest.approx(1 - 0.5 ** (1 / 8), abs=1e-14)
    assert human.dormant[1, 0] == pytest.approx(0.1, abs=1e-14)
    assert main(["solve", str(path), "--planner", "vi", "--json"]) == 0
    assert "value_in_momdp" in json.loads(capsys.readouterr().out)


def test_spec_uav_rejects_unknown_parameters(capsys):
    assert main(["spec", "uav", "--game-arg", "n_g=3"]) == 2
    assert "unknown UAV parameter" in capsys.readouterr().err
    assert main(["spec", "uav", "--k", "3"]) == 2
