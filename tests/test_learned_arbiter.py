"""The learned (RL) arbiter: the Gymnasium view of the games, training, the shipped policy."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")

from gymnasium.utils.env_checker import check_env as gymnasium_check_env  # noqa: E402
from stable_baselines3.common.env_checker import check_env as sb3_check_env  # noqa: E402

from coop_sa.cli import main  # noqa: E402
from coop_sa.errors import ParameterError  # noqa: E402
from coop_sa.play.arbiter_env import encode_observation  # noqa: E402
from coop_sa.play.episode import run_episode  # noqa: E402
from games.uav.arbiters import LEARNED_POLICY, uav_learned_arbiter  # noqa: E402
from planners.baselines import AlwaysArbiter  # noqa: E402
from planners.learned_arbiter import LearnedArbiter, load_policy  # noqa: E402
from planners.train_arbiter import TrainConfig, make_env  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
UAV = TrainConfig(game="uav", out="unused", game_args={"n_f": 5})
# uav-learned by its module path: the name is an entry point, registered when the package is
# (re)installed
UAV_LEARNED = "games.uav.arbiters:uav_learned_arbiter"


def fixed_observations(n: int = 40) -> np.ndarray:
    """A fixed UAV observation sequence (one episode, the arbiter alternating)."""
    env = make_env(UAV)
    obs, _ = env.reset(seed=123)
    seq = [obs]
    for i in range(n):
        obs, _, term, trunc, _ = env.step(i % 2)
        seq.append(obs)
        if term or trunc:
            break
    return np.array(seq)


def test_check_env_uav():
    env = make_env(UAV)
    sb3_check_env(env, warn=False)
    gymnasium_check_env(env, skip_render_check=True)


def test_check_env_angry_birds():
    env = make_env(TrainConfig(game="angry-birds", out="unused"))
    assert env.names["unknown_0"] == ["random", "greedy"]
    sb3_check_env(env, warn=False)
    gymnasium_check_env(env, skip_render_check=True)


def test_encoding_is_one_hot_for_integer_observations():
    env = make_env(UAV)
    obs, _ = env.reset(seed=0)
    raw = env.game.observe("arbiter_0")["observation"]          # row, col, 4 flags, 3 events
    assert raw.tolist() == [0, 0, 0, 0, 0, 0, 0, 0, 0]
    # row and col have 5 values each (0..4), flags 2, last operator 3, action 6, photo 3
    assert obs.shape == (5 + 5 + 4 * 2 + 3 + 6 + 3,)
    assert obs.sum() == 9 and set(np.flatnonzero(obs)) == {0, 5, 10, 12, 14, 16, 18, 21, 27}
    ab = make_env(TrainConfig(game="angry-birds", out="unused"))
    box = ab.box
    np.testing.assert_allclose(encode_observation(np.array([5, 3, 0, -1], np.float32), box),
                               [5 / box.high[0], 3 / box.high[1], 0, 0])


def test_wrapper_plays_the_game_as_run_episode_does():
    """Same episode seed, same arbiter choices: the same team return and episode info."""
    env = make_env(UAV)
    for seed in range(5):
        env.reset(seed=seed)
        total, done, info = 0.0, False, {}
        while not done:
            _, reward, term, trunc, info = env.step(1)
            total += reward
            done = term or trunc
        ops = {a: pool[0] for a, pool in env.pools.items()}
        result = run_episode(env.game, AlwaysArbiter(1), ops, seed=env.episode_seed)
        assert total == result.total_reward
        assert info == result.info


def test_shipped_policy_fast_forward_agrees_with_predict():
    policy, meta = load_policy(str(LEARNED_POLICY),
                               (LEARNED_POLICY / "policy.pt").stat().st_mtime)
    assert meta["algo"] == "recurrent-ppo" and meta["game_args"]["n_f"] == 5
    arbiter = uav_learned_arbiter()
    assert arbiter.name == "uav-learned" and arbiter.path == str(LEARNED_POLICY)
    obs = fixed_observations()
    fast = np.argmax(arbiter.net.sequence(obs), axis=1)
    state, start, slow = None, np.ones(1, dtype=bool), []
    for o in obs:
        action, state = policy.predict(o, state=state, episode_start=start, deterministic=True)
        start[:] = False
        slow.append(int(action))
    assert fast.tolist() == slow


def test_shipped_policy_plays_uav(capsys):
    code = main(["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
                 "--arbiter", UAV_LEARNED, "--game-arg", "n_f=5", "--games", "5",
                 "--no-record", "--no-progress", "--json"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["games"] == 5 and all(r < 0 for r in summary["rewards"])


def test_learned_arbiter_in_the_figure6_tournament(tmp_path, capsys):
    config = tomllib.loads((ROOT / "games/uav/configs/uav_figure6.toml").read_text())
    config["arbiters"]["learned"] = {"name": UAV_LEARNED}
    config["sweep"]["n_f"] = [5]
    path = tmp_path / "uav_learned.toml"
    path.write_text(tomli_w.dumps(config))
    code = main(["tournament", str(path), "--episodes", "3", "--workers", "1", "--no-progress",
                 "--no-record", "--out", str(tmp_path / "out")])
    assert code == 0
    rows = json.loads((tmp_path / "out" / "summary.json").read_text())
    rows = rows["rows"] if isinstance(rows, dict) else rows
    learned = [r for r in rows if r["arbiter"] == "learned"]
    assert len(learned) == 1 and learned[0]["runs"] == 3 and learned[0]["mean"] > 0


def test_learned_arbiter_without_a_path_is_one_line(capsys):
    with pytest.raises(ParameterError, match="learned-arbiter needs path=DIR"):
        LearnedArbiter()
    args = ["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
            "--arbiter", "learned-arbiter", "--games", "1", "--no-record", "--no-progress"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "needs path=DIR" in err[0] and "uav-learned" in err[0]


def test_user_errors_are_one_line(tmp_path, capsys):
    with pytest.raises(ParameterError, match="not a policy folder"):
        LearnedArbiter(path=str(tmp_path))
    args = ["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
            "--arbiter", "learned-arbiter", "--arbiter-arg", f"path={tmp_path}", "--games", "1",
            "--no-record", "--no-progress"]
    assert main(args) == 2
    assert "not a policy folder" in capsys.readouterr().err
    for bad in (["--steps", "0"], ["--op", "pilot_0=uav-human"], ["--reward-scale", "-1"]):
        assert main(["train-arbiter", "uav", "--out", str(tmp_path / "x"), *bad]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("coop-sa: error:")
    (tmp_path / "arbiter.json").write_text("{}")
    (tmp_path / "policy.pt").write_bytes(b"not a policy")
    with pytest.raises(ParameterError, match="bad policy metadata"):
        LearnedArbiter(path=str(tmp_path))


# --- training (the acceptance command, at 20000 steps) ------------------------------------
def train_cli(out: Path, seed: int) -> dict:
    code = main(["train-arbiter", "uav", "--steps", "20000", "--seed", str(seed), "--out",
                 str(out), "--eval-episodes", "30", "--no-progress", "--json"])
    assert code == 0
    return json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    out = tmp_path_factory.mktemp("train") / "seed0"
    return out, train_cli(out, seed=0)


def test_train_arbiter_writes_policy_curve_and_summary(trained):
    out, summary = trained
    for name in ("policy.pt", "arbiter.json", "learning_curve.png", "summary.json",
                 "episodes.csv"):
        assert (out / name).is_file(), name
    assert (out / "learning_curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert summary["config"]["steps"] == 20000 and summary["config"]["algo"] == "recurrent-ppo"
    ev = summary["evaluation"]
    assert set(ev) >= {"learned", "uav-mdp-vi", "uav-momdp-dp"} and ev["episodes"] == 30
    curve = np.loadtxt(out / "episodes.csv", delimiter=",", skiprows=1)
    assert curve[-1, 0] <= 20480 and len(curve) == summary["episodes"] > 100
    assert np.all(np.diff(curve[:, 0]) >= 0) and np.all(curve[:, 1] < 0)
    assert summary["policy_bytes"] < 400_000


@pytest.mark.slow
def test_same_seed_same_policy_other_seed_other_policy(trained, tmp_path):
    out0, _ = trained
    obs = fixed_observations()
    scores0 = LearnedArbiter(path=str(out0)).net.sequence(obs)
    train_cli(tmp_path / "again", seed=0)
    np.testing.assert_array_equal(LearnedArbiter(path=str(tmp_path / "again")).net.sequence(obs),
                                  scores0)
    train_cli(tmp_path / "other", seed=1)
    assert not np.allclose(LearnedArbiter(path=str(tmp_path / "other")).net.sequence(obs),
                           scores0)


def test_docs_python_example_runs(capsys):
    import re

    text = (ROOT / "docs" / "learned_arbiter.md").read_text()
    (code,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    exec(compile(code, "docs/learned_arbiter.md", "exec"), {})
    assert "petrol;" in capsys.readouterr().out
