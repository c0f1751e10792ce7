"""The learned Angry Birds player: a small torch network that scores candidate shots.

The network reads features of one candidate shot (what it aims at, at which arc and power,
what its flight would hit first, what is near the target) and predicts the pigs that shot
kills; the player takes the best-scored candidate. ``train`` fits it on simulated outcomes
of candidate shots in procedurally generated levels (never the shipped ones), with launch
noise, so that the score is what a shot is worth, not what it would be worth if exact.

torch is imported lazily: the rest of coop-sa works without it. The shipped weights are
``operators/angry_birds_learned.pt``; ``coop-sa train angry-birds`` makes new ones.
"""

from __future__ import annotations

import copy
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError, PluginError
from games.angry_birds import levels as level_sets
from games.angry_birds.env import scene_from_observation
from games.angry_birds.physics import BLOCK, PIG, TNT, World
from games.angry_birds.pieces import GROUND_Y, MATERIAL_NAMES
from operators.angry_birds import GreedyPlayer, LaunchPlayer, Shot, first_hit, pig_positions

WEIGHTS = Path(__file__).with_name("angry_birds_learned.pt")
# the level styles `coop-sa train angry-birds --level-set` offers (read through the
# registry) and its default
LEVEL_SETS, DEFAULT_LEVEL_SET = level_sets.LEVEL_SETS, level_sets.EXPERIMENT_LEVEL_SET
KINDS = ("pig", "support", "round", "tnt")
N_FEATURES = 21


def _torch():
    try:
        import torch
    except ImportError:
        raise PluginError("the learned player needs torch: pip install 'coop-sa[learn]' "
                          "(torch==2.13.0, CPU build)") from None
    return torch


def features(observation, world: World, shots: list[Shot]) -> np.ndarray:
    """One row of ``N_FEATURES`` per candidate shot."""
    pigs = pig_positions(observation)
    blocks = np.asarray(observation["blocks"])[np.asarray(observation["block_mask"]) > 0]
    pigs_left = float(observation["state"][1])
    rows = np.zeros((len(shots), N_FEATURES))
    sling = world.slingshot
    for i, shot in enumerate(shots):
        shape, steps = first_hit(world, shot, sling)
        piece = world.pieces.get(shape) if shape is not None else None
        hit = 0 if shape is None else {PIG: 1, BLOCK: 2, TNT: 3}.get(
            piece.kind if piece else 0, 4)
        tx, ty = shot.target
        f = [shot.arc == "high", shot.power, shot.angle / 90.0]
        f += [shot.kind == k for k in KINDS]
        f += [(tx - sling[0]) / 20.0, (ty - GROUND_Y) / 5.0]
        f += [hit == k for k in range(5)]
        mat = int(piece.row[1]) if piece is not None and piece.kind == BLOCK else -1
        f += [mat == m for m in range(len(MATERIAL_NAMES))]
        f += [steps / 240.0]
        near_pigs = np.sum(np.hypot(*(pigs - shot.target).T) < 1.5) if len(pigs) else 0
        near_blocks = np.sum(np.hypot(*(blocks[:, 2:4] - shot.target).T) < 1.5) \
            if len(blocks) else 0
        f += [near_pigs / 3.0, near_blocks / 10.0, pigs_left / 6.0]
        rows[i] = np.asarray(f, dtype=np.float64)
    return rows


def candidate_shots(observation, world: World) -> list[Shot]:
    """The greedy player's candidates (pigs, supports, round blocks, TNT), in its order."""
    return [shot for _, shot in GreedyPlayer(0, 0, simulate=0).candidates(observation, world)]


class ShotScorer:
    """The network, evaluated in numpy (weights loaded with torch)."""

    def __init__(self, layers: list[tuple[np.ndarray, np.ndarray]], mean: np.ndarray,
                 std: np.ndarray, meta: dict):
        self.layers, self.mean, self.std, self.meta = layers, mean, std, meta

    @classmethod
    def load(cls, path: str | Path = WEIGHTS) -> ShotScorer:
        torch = _torch()
        path = Path(path)
        if not path.exists():
            raise PluginError(f"no weights at {path}; run coop-sa train angry-birds")
        blob = torch.load(path, map_location="cpu", weights_only=True)
        state = blob["state_dict"]
        n = len([k for k in state if k.endswith(".weight")])
        layers = [(state[f"{2 * i}.weight"].numpy().astype(np.float64),
                   state[f"{2 * i}.bias"].numpy().astype(np.float64)) for i in range(n)]
        return cls(layers, blob["mean"].numpy().astype(np.float64),
                   blob["std"].numpy().astype(np.float64), json.loads(blob["meta"]))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        h = (x - self.mean) / self.std
        for i, (w, b) in enumerate(self.layers):
            h = h @ w.T + b
            if i < len(self.layers) - 1:
                h = np.maximum(h, 0.0)
        return h[:, 0]


class LearnedPlayer(LaunchPlayer):
    """Takes the candidate shot the trained network scores highest."""

    name = "learned"

    def __init__(self, angle_noise: float = 0.5, power_noise: float = 0.02,
                 weights: str | None = None):
        super().__init__(angle_noise, power_noise)
        self.scorer = ShotScorer.load(weights or WEIGHTS)

    def plan(self, observation) -> tuple[float, float]:
        level, scene = scene_from_observation(observation)
        world = World(level, scene)
        shots = candidate_shots(observation, world)
        if not shots:
            return self.random_pig_shot(observation)
        scores = self.scorer(features(observation, world, shots))
        best = shots[int(np.argmax(scores))]
        return best.angle, best.power


def _net(torch, hidden: int):
    return torch.nn.Sequential(torch.nn.Linear(N_FEATURES, hidden), torch.nn.ReLU(),
                               torch.nn.Linear(hidden, hidden), torch.nn.ReLU(),
                               torch.nn.Linear(hidden, 1))


def collect(levels: int, seed: int, per_state: int, angle_noise: float, power_noise: float,
            progress=None, style: str = DEFAULT_LEVEL_SET) -> tuple[np.ndarray, np.ndarray]:
    """Simulated (features, kills) of candidate shots in generated levels; the game moves
    on by a random one of the simulated shots, so later states are seen too."""
    from games.angry_birds.env import raw_env
    from games.angry_birds.generator import generate

    rng = np.random.default_rng(seed)
    xs, ys = [], []
    for i in range(levels):
        level = generate(int(rng.integers(2**31)) + 1_000_000, name=f"train-{i}", style=style)
        env = raw_env(level=level)
        env.reset(seed=int(rng.integers(2**31)))
        while not all(env.terminations.values()):
            obs = env.observe("known_0")
            lv, scene = scene_from_observation(obs)
            world = World(lv, scene)
            shots = candidate_shots(obs, world)
            if not shots:
                break
            pick = rng.choice(len(shots), size=min(per_state, len(shots)), replace=False)
            chosen = [shots[j] for j in pick]
            xs.append(features(obs, world, chosen))
            outcomes = []
            for shot in chosen:
                angle = float(np.clip(shot.angle + rng.normal(0, angle_noise), -20, 89))
                power = float(np.clip(shot.power + rng.normal(0, power_noise), 0, 1))
                outcomes.append((angle, power, World(lv, scene).shoot(angle, power,
                                                                     record=False).kills))
            ys.append([k for _, _, k in outcomes])
            angle, power, _ = outcomes[int(rng.integers(len(outcomes)))]
            env.step(0)
            env.step(np.array([angle, power]))
        if progress is not None:
            progress(i + 1, levels)
    return np.concatenate(xs), np.concatenate([np.asarray(y, float) for y in ys])


def _shot_data(data: str | Path | None, collect_args: tuple) -> tuple[np.ndarray, np.ndarray]:
    """The (features, kills) to fit: read from ``data`` if it exists, else collected with
    ``collect(*collect_args)`` (and written to ``data`` if given)."""
    if data is not None and Path(data).exists():
        with np.load(data) as saved:
            x, y = saved["x"], saved["y"]
        if x.shape[1:] != (N_FEATURES,):
            raise ParameterError(f"{data}: features of width {x.shape[1:]}, expected "
                                 f"{N_FEATURES}")
        return x, y
    x, y = collect(*collect_args)
    if data is not None:
        np.savez_compressed(data, x=x, y=y)
    return x, y


def _fit(torch, net, xt, yt, tr: np.ndarray, val: np.ndarray, gen: np.random.Generator,
         epochs: int, lr: float) -> int:
    """Adam on MSE in batches of 256 over ``tr`` for ``epochs`` epochs; ``net`` ends with the
    weights of the epoch with the lowest validation error, whose number is returned."""
    opt = torch.optim.Adam(net.parameters(), lr=lr, weight_decay=1e-4)
    batch = 256
    best = (float("inf"), 0, copy.deepcopy(net.state_dict()))
    for epoch in range(epochs):
        perm = torch.tensor(gen.permutation(tr))
        for k in range(0, len(perm), batch):
            idx = perm[k:k + batch]
            opt.zero_grad()
            loss = torch.nn.functional.mse_loss(net(xt[idx]), yt[idx])
            loss.backward()
            opt.step()
        with torch.no_grad():
            v = float(torch.nn.functional.mse_loss(net(xt[val]), yt[val]))
        if v < best[0]:
            best = (v, epoch + 1, copy.deepcopy(net.state_dict()))
    net.load_state_dict(best[2])
    return best[1]


def train(levels: int = 120, seed: int = 0, per_state: int = 8, epochs: int = 200,
          hidden: int = 64, lr: float = 1e-3, angle_noise: float = 0.5,
          power_noise: float = 0.02, out: str | Path = WEIGHTS, progress=None,
          data: str | Path | None = None, style: str = DEFAULT_LEVEL_SET) -> dict[str, Any]:
    """Collect simulated shots in generated levels of ``style`` (the generator's), fit the
    scorer (MSE on kills, the epoch with the lowest validation error is kept), save weights
    to ``out``. ``data``: an .npz of collected shots, reused if it exists, else written
    after collecting."""
    if levels < 1 or per_state < 1 or epochs < 1 or hidden < 1:
        raise ParameterError("levels, per_state, epochs and hidden must all be >= 1")
    torch = _torch()
    t0 = time.perf_counter()
    x, y = _shot_data(data, (levels, seed, per_state, angle_noise, power_noise, progress, style))
    t_collect = time.perf_counter() - t0
    torch.manual_seed(seed)
    gen = np.random.default_rng(seed + 1)
    order = gen.permutation(len(x))
    n_val = max(1, len(x) // 5)
    val, tr = order[:n_val], order[n_val:]
    mean, std = x[tr].mean(0), x[tr].std(0) + 1e-6
    xt = torch.tensor((x - mean) / std, dtype=torch.float32)
    yt = torch.tensor(y, dtype=torch.float32)[:, None]
    net = _net(torch, hidden)
    best_epoch = _fit(torch, net, xt, yt, tr, val, gen, epochs, lr)
    with torch.no_grad():
        val_mse = float(torch.nn.functional.mse_loss(net(xt[val]), yt[val]))
        train_mse = float(torch.nn.functional.mse_loss(net(xt[tr]), yt[tr]))
    baseline = float(np.mean((y[val] - y[tr].mean()) ** 2))
    meta = {"levels": levels, "level_style": style, "seed": seed, "per_state": per_state,
            "epochs": epochs,
            "hidden": hidden, "samples": int(len(x)), "best_epoch": best_epoch,
            "val_mse": val_mse,
            "train_mse": train_mse, "val_mse_constant": baseline,
            "angle_noise": angle_noise, "power_noise": power_noise,
            "collect_seconds": t_collect, "seconds": time.perf_counter() - t0}
    torch.save({"state_dict": net.state_dict(), "mean": torch.tensor(mean),
                "std": torch.tensor(std), "meta": json.dumps(meta)}, out)
    return meta
