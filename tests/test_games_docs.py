"""docs/games.md runs as written: the lane game saved from the page passes PettingZoo's
``api_test`` and ``seed_test`` and offers the contract parts the page says; the page's
commands play and record 500 episodes, replay and verify them, estimate the driver's profile
chain (checked against the game's true chain), run the tournament (100 episodes per arbiter
instead of 300, to fit the test budget) and film an episode."""

from __future__ import annotations

import importlib.util
import json
import math
import re

import pytest

from tests.docs_shell import ROOT, code_blocks, run_shell

DOC = (ROOT / "docs" / "games.md").read_text()
GAME, CHECK = code_blocks(DOC, "python")[:2]
SHELL = code_blocks(DOC, "sh")
FILM = next(b for b in SHELL if "--render" in b)
EPISODES = 100                      # tournament episodes per arbiter (the page plays 300)
Z = 4.0                             # standard errors a count-based estimate may be off


def _run(block: str, cwd):
    path = f"export PYTHONPATH=$PWD:{ROOT}"     # the worktree's coop_sa, then the game
    proc = run_shell(f"{path}\n" + block.replace("export PYTHONPATH=$PWD", path), cwd)
    assert proc.returncode == 0, f"{block}\n{proc.stderr[-3000:]}"
    return proc.stdout


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """The page's files in a folder of their own, and the output of each of its shell blocks
    but the film, in order."""
    d = tmp_path_factory.mktemp("lane")
    (d / "lane_game.py").write_text(GAME)
    (d / "check_lane.py").write_text(CHECK)
    config = code_blocks(DOC, "toml")[0]
    short = config.replace("episodes = 300", f"episodes = {EPISODES}")
    assert short != config
    (d / "lane-tournament.toml").write_text(short)
    out = {block: _run(block, d) for block in SHELL if block is not FILM}
    return d, out


def _output(page, command: str) -> str:
    return next(text for block, text in page[1].items() if command in block)


def _game_module(folder):
    spec = importlib.util.spec_from_file_location("lane_game_from_docs", folder / "lane_game.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_game_passes_pettingzoo_tests_and_offers_its_parts(page):
    folder, _ = page
    assert "lane_game passes api_test and seed_test" in _output(page, "check_lane.py")
    from coop_sa.play import contract

    lane = _game_module(folder)
    env = lane.env()
    offered = {p.__name__ for p in contract.CONTRACT if contract.offers(env, p)}
    assert offered == {"AbstractState", "EpisodeInfo", "Profiles", "Score", "Scene"}
    assert f"({len(GAME.splitlines())} lines)" in DOC
    assert len(GAME.splitlines()) <= 140
    env.reset(seed=0)
    assert env.possible_agents == ["arbiter_0", "driver_0", "assist_0"]
    assert env.unwrapped.abstract_state() == "0:+0"
    frame = env.unwrapped.scene_frame()
    assert frame.dtype.name == "uint8" and frame.ndim == 3 and frame.shape[2] == 3


def test_play_records_and_every_episode_replays_exactly(page):
    played = _output(page, "--games 500")
    assert "500 games from seed 0" in played
    line = re.search(r"mean reward .*", played).group(0)
    assert line in DOC                                  # the page prints what it printed
    replayed = _output(page, "--verify")
    assert "episodes 500 unique (500 complete" in replayed
    assert "verified 500 episode(s): 500 replay exactly, 0 differ" in replayed


def _drift_rate(profile: dict) -> tuple[int, int]:
    """(drifts, transitions) pooled over a chain's rows: with ``Steer`` a segment ends off
    the centre exactly when the car drifted."""
    k = n = 0
    for row in profile["rows"].values():
        for label, cell in row["successors"].items():
            n += cell["count"]
            k += cell["count"] * (not label.endswith(":+0"))
    return k, n


def _close(k: float, n: float, p: float) -> bool:
    """k successes in n trials fit probability p within Z binomial standard errors."""
    return abs(k / n - p) <= Z * math.sqrt(p * (1 - p) / n)


def test_labelled_estimate_matches_the_true_chains(page):
    folder, _ = page
    lane = _game_module(folder)
    report = json.loads((folder / "lane-model.estimate.json").read_text())["operators"]
    driver, assist = report["driver"], report["assist"]
    dyn = driver["dynamics"]
    assert dyn["method"] == "labels" and dyn["profiles"] == ["alert", "drowsy"]
    assert dyn["initial"]["p"] == [1.0, 0.0]
    active, dormant = dyn["active"]["counts"], dyn["dormant"]["counts"]
    assert active[1][0] == 0 and dormant[0][1] == 0     # no recovery driving, no tiring resting
    assert _close(active[0][1], sum(active[0]), lane.HAZARD), active
    assert _close(dormant[1][0], sum(dormant[1]), lane.RECOVER), dormant
    for chain, truth in ((driver["profiles"]["alert"], lane.DRIFT["alert"]),
                         (driver["profiles"]["drowsy"], lane.DRIFT["drowsy"]),
                         (assist["profiles"]["default"], lane.DRIFT["assist"])):
        assert _close(*_drift_rate(chain), truth), (truth, _drift_rate(chain))
    # the page's table shows these numbers
    for i, j, mode in ((0, 1, "active"), (1, 0, "dormant")):
        m = dyn[mode]
        cells = f"{m['matrix'][i][j]:.4f} [{m['ci95_low'][i][j]:.4f}, {m['ci95_high'][i][j]:.4f}]"
        assert cells in DOC, cells
    from coop_sa.formalism.spec import load_spec

    spec = load_spec(folder / "lane-model.toml")
    assert spec.operator("driver").hidden and not spec.operator("assist").hidden
    ends = [s for s, t in zip(spec.env_states, spec.terminal, strict=True) if t]
    assert ends and all(s.startswith("10:") for s in ends)
    assert len(spec.env_states) == 31 == len(load_spec(folder / "lane-em.toml").env_states)


def test_latent_estimate_finds_the_chain_without_labels(page):
    folder, _ = page
    lane = _game_module(folder)
    driver = json.loads((folder / "lane-em.estimate.json").read_text())["operators"]["driver"]
    dyn = driver["dynamics"]
    assert driver["latent"] and driver["labels"] == ["alert", "drowsy"]
    assert dyn["method"] == "em" and dyn["fit"]["converged"], dyn["fit"]
    assert dyn["initial"]["p"][0] > 0.95                 # profile0: the one episodes start in
    for mode, (i, j), truth in (("active", (0, 1), lane.HAZARD),
                                ("dormant", (1, 0), lane.RECOVER)):
        m = dyn[mode]                                    # within the bootstrap interval
        assert m["ci95_low"][i][j] <= truth <= m["ci95_high"][i][j], (mode, m)
        assert m["matrix"][j][i] < 0.02, (mode, m)        # where the truth is 0: a little mass
    rate = {p: _drift_rate(driver["profiles"][p]) for p in dyn["profiles"]}
    rate = {p: k / n for p, (k, n) in rate.items()}
    assert rate["alert"] < lane.DRIFT["assist"] < rate["drowsy"], rate


def test_tournament_compares_the_arbiters(page):
    folder, _ = page
    rows = {r["arbiter"]: r for r in json.loads((folder / "lane-out" / "summary.json")
                                                .read_text())}
    assert set(rows) == {"alternate", "random", "driver", "assist", "mdp", "momdp",
                         "momdp-em", "oracle"}
    assert all(r["runs"] == EPISODES and r["diff_runs"] == EPISODES for r in rows.values())
    # the merged MDP's driver never tires (P(alert) = 1 at the start): always the driver,
    # the same episodes
    returns: dict[str, dict[int, float]] = {}
    for line in (folder / "lane-out" / "episodes.jsonl").read_text().splitlines()[1:]:
        r = json.loads(line)
        returns.setdefault(r["arbiter"], {})[r["seed"]] = r["return"]
    assert returns["mdp"] == returns["driver"]
    # the MOMDP on the learnt model beats the best model-free arbiter (paired 95% CI above 0);
    # the oracle, which sees the profile, beats it
    momdp = rows["momdp"]
    assert momdp["diff_mean"] - momdp["diff_ci95"] > 0, momdp
    assert rows["oracle"]["mean"] > momdp["mean"] > max(
        rows[a]["mean"] for a in ("alternate", "random", "driver", "assist"))


def test_film(page):
    folder, _ = page
    lane = _game_module(folder)
    out = _run(FILM, folder)
    frames = 1 + 2 * lane.LaneGame().length             # the first scene, 2 frames a segment
    assert f"seed 10001), {frames} frames" in out
    from PIL import Image, ImageSequence

    gif = Image.open(folder / "lane.gif")
    # a GIF merges equal consecutive frames (adding their durations) and keeps durations in
    # whole centiseconds (less than 10 ms lost per stored frame): every frame's 67 ms (15 fps)
    # must be there
    stored = [f.info["duration"] for f in ImageSequence.Iterator(gif)]
    assert 1 < len(stored) <= frames
    assert 0 <= frames * round(1000 / 15) - sum(stored) < 10 * len(stored), stored
