"""Train an arbiter with Stable-Baselines3 / sb3-contrib on a coop-sa game (``train-arbiter``).

The learner sees the game through ``coop_sa.play.arbiter_env.ArbiterEnv`` (its own observations
and the team reward; the operators are fixed policies inside). The default algorithm is
sb3-contrib's RecurrentPPO: the belief over hidden profiles depends on the whole history,
and an LSTM policy can carry that history, while PPO and DQN (also offered) see only the
current observation. After training the policy is saved, played greedily on evaluation seeds
next to reference arbiters (for UAV the MDP and the exact MOMDP), and the learning curve is
drawn with their values as lines.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.play import registry
from coop_sa.play.arbiter_env import ArbiterEnv
from coop_sa.play.episode import run_episode
from coop_sa.play.players import draw_players, player_rng
from planners.learned_arbiter import LearnedArbiter, algorithm_class
from planners.policy_files import (
    POLICY_FILE,
    convert_policy,  # noqa: F401 - what --convert runs
    save_policy,
)

ALGOS = ("recurrent-ppo", "ppo", "dqn")
N_ENVS = 8

# Defaults for the shipped games: the operators inside the environment, the reference
# arbiters drawn on the curve, and a reward scale that brings a round's reward near 1.
GAME_DEFAULTS: dict[str, dict[str, Any]] = {
    "uav": {"operators": {"human_0": ["uav-human"], "auto_0": ["uav-auto"]},
            "references": ["uav-mdp-vi", "uav-momdp-dp"], "reward_scale": 0.01},
    "angry-birds": {"operators": {"known_0": ["known"], "unknown_0": ["random", "greedy"]},
                    "references": [], "reward_scale": 1.0},
}


def hyperparameters(algo: str) -> dict[str, Any]:
    """The library settings each algorithm is trained with (stated in the docs)."""
    common = {"gamma": 0.999, "learning_rate": 3e-4}
    if algo == "recurrent-ppo":
        return {**common, "n_steps": 256, "batch_size": 512, "ent_coef": 0.01,
                "policy_kwargs": {"lstm_hidden_size": 64, "net_arch": [64]}}
    if algo == "ppo":
        return {**common, "n_steps": 256, "batch_size": 512,
                "policy_kwargs": {"net_arch": [64, 64]}}
    return {**common, "learning_starts": 1000, "buffer_size": 100_000,
            "exploration_fraction": 0.3, "policy_kwargs": {"net_arch": [64, 64]}}


@dataclass
class TrainConfig:
    game: str
    out: str
    algo: str = "recurrent-ppo"
    steps: int = 500_000
    seed: int = 0
    game_args: dict[str, Any] = field(default_factory=dict)
    operators: dict[str, list[str]] = field(default_factory=dict)
    references: list[str] | None = None
    reward_scale: float | None = None
    eval_episodes: int = 1000

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ParameterError(f"--algo must be one of {', '.join(ALGOS)}, got {self.algo!r}")
        if self.steps < 1:
            raise ParameterError(f"--steps must be >= 1, got {self.steps}")
        if self.eval_episodes < 1:
            raise ParameterError(f"--eval-episodes must be >= 1, got {self.eval_episodes}")
        defaults = GAME_DEFAULTS.get(self.game, {})
        self.operators = {**defaults.get("operators", {}), **self.operators}
        if self.references is None:
            self.references = list(defaults.get("references", []))
        if self.reward_scale is None:
            self.reward_scale = float(defaults.get("reward_scale", 1.0))
        if not self.reward_scale > 0:
            raise ParameterError(f"--reward-scale must be > 0, got {self.reward_scale}")


def make_env(config: TrainConfig) -> ArbiterEnv:
    """The game seen by its arbiter, with the configured operators inside."""
    game = registry.build("games", config.game, dict(config.game_args))
    agents = list(game.possible_agents)[1:]
    missing = [a for a in agents if a not in config.operators]
    unknown = sorted(set(config.operators) - set(agents))
    if missing or unknown:
        raise ParameterError(f"game {config.game!r} has operator agents {agents}; give each "
                             f"one --op AGENT=NAME (missing {missing}, unknown {unknown})")
    pools = {a: [registry.build("operators", n, {}, config.game_args)
                 for n in config.operators[a]] for a in agents}
    return ArbiterEnv(game, pools, names={a: list(config.operators[a]) for a in agents})


class _Progress:
    """An SB3 callback: a progress bar and every finished episode's (step, return)."""

    def __new__(cls, total: int, show: bool):
        from stable_baselines3.common.callbacks import BaseCallback
        from tqdm import tqdm

        class Progress(BaseCallback):
            def _on_training_start(self) -> None:
                self.bar = tqdm(total=total, desc="train-arbiter", unit="step",
                                file=sys.stderr, disable=not show)
                self.curve: list[tuple[int, float]] = []

            def _on_step(self) -> bool:
                self.bar.update(self.training_env.num_envs)
                for info in self.locals.get("infos", []):
                    if "episode" in info:
                        self.curve.append((self.num_timesteps, float(info["episode"]["r"])))
                return True

            def _on_training_end(self) -> None:
                self.bar.close()

        return Progress()


def train(config: TrainConfig, progress: bool = True) -> dict[str, Any]:
    """Train, save the policy in ``config.out``, evaluate, plot; return the summary."""
    import torch
    from gymnasium.wrappers import TransformReward
    from stable_baselines3.common.env_util import make_vec_env

    torch.set_num_threads(1)   # small networks; also what makes seeded runs repeat exactly
    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    make_env(config)  # a bad game, operator or parameter fails here, before any training
    scale = config.reward_scale
    venv = make_vec_env(lambda: make_env(config), n_envs=N_ENVS, seed=config.seed,
                        wrapper_class=lambda e: TransformReward(e, lambda r: r * scale))
    policy = "MlpLstmPolicy" if config.algo == "recurrent-ppo" else "MlpPolicy"
    model = algorithm_class(config.algo)(policy, venv, seed=config.seed, device="cpu",
                                         verbose=0, **hyperparameters(config.algo))
    callback = _Progress(config.steps, progress)
    start, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=config.steps, callback=callback)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    meta = {"algo": config.algo, "game": config.game, "game_args": config.game_args,
            "operators": config.operators, "steps": config.steps, "seed": config.seed,
            "reward_scale": scale, "hyperparameters": hyperparameters(config.algo)}
    save_policy(out, model.policy, meta)   # weights and JSON: no pickle, no optimiser state
    curve = np.array(callback.curve, dtype=np.float64).reshape(-1, 2)
    np.savetxt(out / "episodes.csv", curve, delimiter=",", header="step,return", comments="",
               fmt=["%d", "%.6g"])
    evaluation = evaluate(config, str(out), progress)
    summary = {"config": asdict(config), "train_seconds": wall, "train_cpu_seconds": cpu,
               "episodes": len(curve),
               "policy_bytes": (out / POLICY_FILE).stat().st_size, "evaluation": evaluation}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot_curve(curve, evaluation, out / "learning_curve.png", f"{config.game} {config.algo}")
    return summary


def evaluate(config: TrainConfig, policy_dir: str, progress: bool = True) -> dict[str, Any]:
    """The learned arbiter and the references on the same seeds 0..N-1: mean return, 95% CI,
    and the paired difference learned − reference."""
    from tqdm import tqdm

    from coop_sa.stats import mean_ci

    env = make_env(config)
    arbiters = {"learned": LearnedArbiter(path=policy_dir)}
    for name in config.references or []:
        arbiters[name] = registry.build("arbiters", name, {}, config.game_args)
    draw = player_rng(config.seed)   # the same players on seed i for every arbiter
    lineups = [draw_players(env.pools, env.names, draw) for _ in range(config.eval_episodes)]
    returns: dict[str, np.ndarray] = {}
    for label, arbiter in arbiters.items():
        values = []
        for i in tqdm(range(config.eval_episodes), desc=f"evaluate {label}", unit="game",
                      file=sys.stderr, disable=not progress):
            lineup = lineups[i]
            result = run_episode(env.game, arbiter, lineup.operators, seed=i,
                                 options=lineup.options())
            values.append(result.total_reward)
        returns[label] = np.asarray(values)
    out: dict[str, Any] = {"episodes": config.eval_episodes,
                           "seeds": f"0..{config.eval_episodes - 1}"}
    for label, values in returns.items():
        mean, _, half = mean_ci(values)
        out[label] = {"mean": mean, "ci95": half}
        if label != "learned":
            diff, _, diff_half = mean_ci(returns["learned"] - values)
            out[label].update(learned_minus_this=diff, learned_minus_this_ci95=diff_half)
    return out


def plot_curve(curve: np.ndarray, evaluation: dict[str, Any], path: Path, title: str) -> None:
    """Episode return against training steps (a moving mean), references as lines."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    if len(curve):
        k = max(1, min(500, len(curve) // 20))
        smooth = np.convolve(curve[:, 1], np.ones(k) / k, mode="valid")
        ax.plot(curve[:, 0], curve[:, 1], ".", ms=1, alpha=0.15, color="grey")
        ax.plot(curve[k - 1:, 0], smooth, color="C0", label=f"training episodes (mean of {k})")
    for i, (label, stats) in enumerate(evaluation.items()):
        if isinstance(stats, dict):
            ax.axhline(stats["mean"], ls="--", color=f"C{i + 1}",
                       label=f"{label} (greedy, {evaluation['episodes']} seeds): "
                             f"{stats['mean']:.1f}")
    ax.set_xlabel("training steps (arbiter decisions)")
    ax.set_ylabel("episode return (team reward)")
    ax.set_title(title)
    if len(curve):
        lo, hi = np.percentile(curve[:, 1], [2, 100])
        ax.set_ylim(lo, hi + 0.05 * (hi - lo) + 1e-9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
