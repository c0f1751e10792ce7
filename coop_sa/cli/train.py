"""``coop-sa train angry-birds``: fit the learned Angry Birds player and save its weights."""

from __future__ import annotations

import json
import sys

from coop_sa.cli.lazy import level_set_option
from coop_sa.errors import ParameterError
from coop_sa.limits import seed_argument
from coop_sa.play import registry


def register(sub) -> None:
    p = sub.add_parser(
        "train", help="train a learned player (angry-birds)",
        description="Simulate candidate shots in procedurally generated Angry Birds levels "
                    "(with launch noise), fit the learned player's shot scorer on the pigs "
                    "they kill, and save the weights (needs torch: coop-sa[learn]). See "
                    "docs/angry_birds.md.")
    p.add_argument("game", help="the game whose player to train (angry-birds)")
    p.add_argument("--levels", type=int, default=120,
                   help="generated levels to collect shots in (default: 120)")
    p.add_argument("--per-state", type=int, default=8,
                   help="candidate shots simulated per game state (default: 8)")
    p.add_argument("--epochs", type=int, default=200,
                   help="training epochs; the one with the lowest validation error is kept "
                        "(default: 200)")
    p.add_argument("--hidden", type=int, default=64, help="hidden units per layer (64)")
    p.add_argument("--lr", type=float, default=1e-3, help="Adam learning rate (1e-3)")
    p.add_argument("--seed", type=seed_argument, default=0,
                   help="seed of levels, noise, init (0)")
    p.add_argument("--out", default=None,
                   help="weights file (default: the shipped operators/angry_birds_learned.pt)")
    p.add_argument("--data", default=None, metavar="FILE.npz",
                   help="collected shots: reused if FILE exists, else written after collecting")
    level_set_option(p, "trainers", "style of the generated training levels")
    p.add_argument("--json", action="store_true", help="print the training summary as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.game not in registry.names("trainers"):
        raise ParameterError(f"no trainer for game {args.game!r}; trainable: "
                             f"{', '.join(registry.names('trainers'))}")
    trainer = registry.resolve("trainers", args.game)

    def progress(done: int, total: int) -> None:
        if sys.stderr.isatty():
            print(f"\rcollecting: level {done}/{total}", end="", file=sys.stderr, flush=True)

    out = args.out or trainer.WEIGHTS
    meta = trainer.train(levels=args.levels, seed=args.seed, per_state=args.per_state,
                 epochs=args.epochs, hidden=args.hidden, lr=args.lr, out=out,
                 progress=progress, data=args.data, style=str(args.level_set))
    if sys.stderr.isatty():
        print(file=sys.stderr)
    if args.json:
        print(json.dumps({"out": str(out), **meta}))
    else:
        print(f"trained on {meta['samples']} simulated shots from {meta['levels']} levels in "
              f"{meta['seconds']:.0f} s; validation MSE {meta['val_mse']:.3f} (constant "
              f"predictor {meta['val_mse_constant']:.3f}); wrote {out}")
    return 0
