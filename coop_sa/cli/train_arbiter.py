"""``coop-sa train-arbiter GAME``: train a learned arbiter with Stable-Baselines3 (RL)."""

from __future__ import annotations

import json

from coop_sa.cli.play import _pairs, _value
from coop_sa.errors import ParameterError
from coop_sa.play import registry


def register(sub) -> None:
    p = sub.add_parser(
        "train-arbiter", help="train a learned (RL) arbiter on a game; play it as learned-arbiter",
        description="Train an arbiter with Stable-Baselines3 / sb3-contrib on GAME seen by its "
                    "arbiter (the operators are fixed policies inside the environment), save "
                    "the policy in DIR, evaluate it greedily next to reference arbiters, and "
                    "draw learning_curve.png. Play it with --arbiter learned-arbiter "
                    "--arbiter-arg path=DIR. See docs/learned_arbiter.md.")
    p.add_argument("game", nargs="?", help="game name (uav, angry-birds, ...)")
    p.add_argument("--convert", metavar="DIR", default=None,
                   help="instead of training: rewrite a policy folder of the old format (a "
                        "pickle, which can run code when opened: only for a folder you "
                        "trust) as weights plus JSON, keeping the old file as policy.pt.old")
    p.add_argument("--algo", default="recurrent-ppo", choices=["recurrent-ppo", "ppo", "dqn"],
                   help="learning algorithm (default: recurrent-ppo, an LSTM policy)")
    p.add_argument("--steps", type=int, default=500_000,
                   help="training steps, i.e. arbiter decisions (default: 500000)")
    p.add_argument("--seed", type=int, default=0, help="seed of training and evaluation (0)")
    p.add_argument("--out", default="results/train-arbiter", metavar="DIR",
                   help="output folder (default: results/train-arbiter)")
    p.add_argument("--game-arg", action="append", default=[], metavar="KEY=VALUE",
                   help="keyword argument for the game, e.g. n_f=5 (VALUE is JSON, else a "
                        "string); repeatable")
    p.add_argument("--op", action="append", default=[], metavar="AGENT=NAME",
                   help="operator NAME for AGENT inside the environment; a comma list draws "
                        "one per episode (default for uav: uav-human, uav-auto; for "
                        "angry-birds: known, random|greedy)")
    p.add_argument("--reference", action="append", default=None, metavar="ARBITER",
                   help="reference arbiter evaluated on the same seeds and drawn on the curve; "
                        "repeatable (default for uav: uav-mdp-vi and uav-momdp-dp)")
    p.add_argument("--eval-episodes", type=int, default=1000,
                   help="evaluation episodes, seeds 0..N-1 (default: 1000)")
    p.add_argument("--reward-scale", type=float, default=None,
                   help="factor on the reward the learner sees (default: 0.01 for uav, 1 else)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args) -> int:
    trainer = registry.resolve("planners", "train-arbiter")
    if args.convert is not None:
        print(f"converted {trainer.convert_policy(args.convert)}: weights in policy.pt, "
              "the network in arbiter.json; the old file is policy.pt.old")
        return 0
    if args.game is None:
        raise ParameterError("train-arbiter needs GAME (or --convert DIR)")
    operators = {agent: [n.strip() for n in names.split(",") if n.strip()]
                 for agent, names in _pairs(args.op, "--op")}
    config = trainer.TrainConfig(
        game=args.game, out=args.out, algo=args.algo, steps=args.steps, seed=args.seed,
        game_args={k: _value(v, f"--game-arg {k}") for k, v in _pairs(args.game_arg, "--game-arg")},
        operators=operators, references=args.reference, reward_scale=args.reward_scale,
        eval_episodes=args.eval_episodes)
    summary = trainer.train(config, progress=not args.no_progress)
    if args.json:
        print(json.dumps(summary))
        return 0
    ev = summary["evaluation"]
    print(f"trained {args.algo} on {args.game} for {args.steps} steps in "
          f"{summary['train_seconds']:.1f} s; policy in {args.out}")
    for label, stats in ev.items():
        if isinstance(stats, dict):
            line = f"  {label}: mean return {stats['mean']:.2f} ± {stats['ci95']:.2f}"
            if "learned_minus_this" in stats:
                line += (f"; learned − {label} {stats['learned_minus_this']:+.2f} ± "
                         f"{stats['learned_minus_this_ci95']:.2f} (paired)")
            print(line)
    print(f"  over {ev['episodes']} evaluation episodes; curve in {args.out}/learning_curve.png")
    return 0
