"""``coop-sa play GAME``: play games with an arbiter and operators, print the mean ± 95% CI.

Nothing here knows a particular game: the game, the operators and the arbiter are registry
names (built-in, entry point or ``package.module:Name``). ``--known`` / ``--unknown`` are
shorthands for ``--op known_0=NAME`` / ``--op unknown_0=NAME``; any game's operator agents
can be set with ``--op AGENT=NAME``.
"""

from __future__ import annotations

import json
import math
import os
import sys
from typing import Any

import numpy as np

from coop_sa.cli.record_options import add_record_arguments, recorder_from_args
from coop_sa.errors import ParameterError, SessionAborted
from coop_sa.limits import seed_argument
from coop_sa.play import registry
from coop_sa.play.episode import identity_options, mismatch_summary
from coop_sa.play.provenance import built_from
from coop_sa.recording.recorder import run_recorded

ALIASES = {"known": "known_0", "unknown": "unknown_0"}


def register(sub) -> None:
    p = sub.add_parser(
        "play", help="play a game with an arbiter and operators; mean reward with 95%% CI",
        description="Play GAMES episodes of GAME (seeds SEED, SEED+1, ...) with the given "
                    "arbiter and operators and print the mean team reward (for Angry Birds: "
                    "pigs killed) with a 95% confidence interval. See docs/angry_birds.md.")
    p.add_argument("game", help="game name (e.g. angry-birds) or package.module:factory")
    p.add_argument("--known", metavar="NAME", help="operator of agent known_0")
    p.add_argument("--unknown", metavar="NAME",
                   help="operator of agent unknown_0; a comma list (random,greedy) draws one "
                        "per game, uniformly, as its hidden identity")
    p.add_argument("--op", action="append", default=[], metavar="AGENT=NAME",
                   help="operator NAME for agent AGENT (any game); repeatable")
    p.add_argument("--op-arg", action="append", default=[], metavar="AGENT.KEY=VALUE",
                   help="keyword argument for an agent's operator, e.g. "
                        "known_0.angle_noise=1.0 (VALUE is JSON, else a string); repeatable")
    p.add_argument("--arbiter", default="alternate",
                   help="arbiter name (default: alternate); model-free ones: always-known, "
                        "always-unknown, alternate, random")
    p.add_argument("--arbiter-arg", action="append", default=[], metavar="KEY=VALUE",
                   help="keyword argument for the arbiter, e.g. sims=2000 or spec=m.toml "
                        "(VALUE is JSON, else a string); repeatable. Arbiters that take "
                        "game_params also get the --game-arg values")
    p.add_argument("--games", type=int, default=10, help="episodes to play (default: 10)")
    p.add_argument("--seed", type=seed_argument, default=0,
                   help="seed of the first episode (default 0)")
    p.add_argument("--level", metavar="FILE", help="level file (game argument level=FILE)")
    p.add_argument("--game-arg", action="append", default=[], metavar="KEY=VALUE",
                   help="keyword argument for the game factory (VALUE is JSON, else a "
                        "string); repeatable")
    p.add_argument("--render", metavar="OUT.gif",
                   help="write the first episode as a film (.gif, or .mp4): every shot's "
                        "flight and every move, beside the side panel")
    p.add_argument("--fps", type=int, default=None,
                   help="frames per second of the window and the film (default: 30 with a "
                        "window, else 15)")
    p.add_argument("--json", action="store_true", help="print a JSON summary instead")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_record_arguments(p)
    # one MCAP file per run: finished episodes are flushed as complete chunks (cheapest)
    p.set_defaults(func=run, record_per="run")


def _value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def _pairs(items: list[str], what: str) -> list[tuple[str, str]]:
    out = []
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ParameterError(f"{what} {item!r} is not of the form KEY=VALUE")
        out.append((key.strip(), value.strip()))
    return out


def _view_kwargs(args, game_kwargs: dict, choices: dict[str, list[str]]) -> dict[str, Any]:
    """How the game is shown (``render_mode``, ``fps``), taken out of ``game_kwargs``: no part
    of the game, so neither passed to operators nor recorded. A person-operator (one whose
    class has ``needs_window``) or ``render_mode=human`` opens the window, after checking
    that there is a display; ``--render`` films in ``rgb_array`` mode otherwise."""
    view = {k: game_kwargs.pop(k) for k in ("render_mode", "fps") if k in game_kwargs}
    person = any(getattr(registry.resolve("operators", n), "needs_window", False)
                 for names in choices.values() for n in names)
    if person or view.get("render_mode") == "human":
        from coop_sa.view.window import require_display

        require_display()
        view["render_mode"] = "human"
    elif args.render:
        view["render_mode"] = "rgb_array"
    fps = args.fps or view.get("fps")
    if args.render:
        from coop_sa.view.film import check_filmable, check_output

        check_output(args.render, fps or 15)
        check_filmable(args.game, game_kwargs)
    if fps or args.render:
        view["fps"] = fps or (30 if view.get("render_mode") == "human" else 15)
    return view


def confidence(values: list[float]) -> tuple[float, float]:
    """Mean and the half-width of its 95% Student-t interval (0 for one value)."""
    from scipy import stats

    x = np.asarray(values, dtype=np.float64)
    mean = float(x.mean())
    if len(x) < 2:
        return mean, 0.0
    half = float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))
    return mean, half


def bounded(mean: float, half: float, bounds) -> tuple[float, float]:
    """The interval mean +- half, clipped to the metric's ``(low, high)`` range if the game
    declares one (``metadata["reward_bounds"]``): no interval claims impossible values."""
    low, high = mean - half, mean + half
    if bounds is not None:
        low, high = max(low, float(bounds[0])), min(high, float(bounds[1]))
    return low, high


def run(args) -> int:
    from tqdm import tqdm

    if args.games < 1:
        raise ParameterError(f"--games must be >= 1, got {args.games}")
    if os.getcwd() not in sys.path:    # a user's own module:Class may sit in the cwd
        sys.path.append(os.getcwd())
    game_kwargs = {k: _value(v) for k, v in _pairs(args.game_arg, "--game-arg")}
    if args.level:
        game_kwargs["level"] = args.level
    choices: dict[str, list[str]] = {}
    for alias, agent in ALIASES.items():
        value = getattr(args, alias)
        if value:
            choices[agent] = [v.strip() for v in value.split(",") if v.strip()]
    for agent, name in _pairs(args.op, "--op"):
        choices[agent] = [v.strip() for v in name.split(",") if v.strip()]
    empty = [a for a, names in choices.items() if not names]
    if empty:
        raise ParameterError(f"no operator name given for {', '.join(empty)} (a name, or a "
                             "comma list such as random,greedy)")
    view = _view_kwargs(args, game_kwargs, choices)
    env = registry.build("games", args.game, {**game_kwargs, **view})
    agents = list(env.possible_agents)
    unknown_agents = sorted(set(choices) - set(agents[1:]))
    if unknown_agents:
        raise ParameterError(f"game {args.game!r} has no operator agent "
                             f"{', '.join(unknown_agents)}; its operators are "
                             f"{', '.join(agents[1:])}")
    missing = [a for a in agents[1:] if a not in choices]
    if missing:
        raise ParameterError(f"no operator for {', '.join(missing)} (use --op AGENT=NAME"
                             + (" or --known/--unknown" if set(missing) & set(ALIASES.values())
                                else "") + ")")
    op_kwargs: dict[str, dict[str, Any]] = {a: {} for a in agents[1:]}
    for key, value in _pairs(args.op_arg, "--op-arg"):
        agent, dot, arg = key.partition(".")
        if not dot or agent not in op_kwargs:
            raise ParameterError(f"--op-arg {key!r}: expected AGENT.KEY with AGENT one of "
                                 f"{', '.join(agents[1:])}")
        op_kwargs[agent][arg] = _value(value)
    pools = {a: {n: registry.build("operators", n, op_kwargs[a], game_kwargs)
                 for n in choices[a]} for a in agents[1:]}
    arbiter_kwargs = {k: _value(v) for k, v in _pairs(args.arbiter_arg, "--arbiter-arg")}
    arbiter = registry.build("arbiters", args.arbiter, arbiter_kwargs, game_kwargs)
    recorder = recorder_from_args(args, game=args.game, game_args=game_kwargs,
                                  meta={"command": "play"})
    draw = np.random.default_rng(np.random.SeedSequence([args.seed, 7919]))
    totals: list[float] = []
    infos: list[dict] = []
    film = None
    by_identity: dict[str, list[float]] = {}
    bar = tqdm(range(args.games), desc=f"play {args.game}", unit="game", file=sys.stderr,
               disable=True if args.no_progress or view.get("render_mode") == "human"
               else None)
    try:
        for i in bar:
            seed = args.seed + i
            operators, players = {}, {}
            for agent in agents[1:]:
                names = choices[agent]
                players[agent] = names[int(draw.integers(len(names)))] if len(names) > 1 \
                    else names[0]
                operators[agent] = pools[agent][players[agent]]
            options = {"players": players, **identity_options(operators, players)}
            filming = args.render and i == 0
            if filming:
                film = _film(arbiter)
            if view.get("render_mode") != "human" and hasattr(env.unwrapped, "film_shots"):
                env.unwrapped.film_shots = filming   # only a film shows them
            result = run_recorded(recorder, env, arbiter, operators, seed, options=options,
                                  subscribers=(film,) if filming else ())
            totals.append(result.total_reward)
            infos.append(result.info)
            key = ",".join(f"{a}={players[a]}" for a in agents[1:])
            by_identity.setdefault(key, []).append(result.total_reward)
    except SessionAborted:
        env.close()
        where = "not recorded (--no-record)"
        if recorder is not None:
            kept = recorder.episodes_written > len(totals)   # else it quit at a reset
            recorder.close()
            where = (f"recorded as aborted in {recorder.last_path}" if kept else
                     "had not started (nothing to record)")
        print(f"coop-sa: the window was closed: episode {len(totals)} (seed "
              f"{args.seed + len(totals)}) {where}; {len(totals)} finished before it")
        return 0
    env.close()
    if recorder is not None:
        recorder.close()
    if film is not None:
        film.save(args.render, view["fps"])
    mean, half = confidence(totals)
    metadata = getattr(env.unwrapped, "metadata", {})
    reward_name = metadata.get("reward_name", "reward")
    low, high = bounded(mean, half, metadata.get("reward_bounds"))
    summary = {"game": args.game, "arbiter": args.arbiter, "operators": choices,
               "games": len(totals), "seed": args.seed, "mean_reward": mean,
               f"mean_{reward_name}": mean, "ci95": half, "ci95_low": low,
               "ci95_high": high, "rewards": totals,
               "model_mismatches": [i.get("model_mismatches") for i in infos],
               "by_players": {k: {"games": len(v), "mean": confidence(v)[0],
                                  "ci95": confidence(v)[1]} for k, v in by_identity.items()}}
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{args.game}: arbiter {args.arbiter}, "
              + ", ".join(f"{a}={'|'.join(n)}" for a, n in choices.items())
              + f", {len(totals)} games from seed {args.seed}")
        clipped = (low, high) != (mean - half, mean + half)
        bounds = metadata.get("reward_bounds")
        print(f"mean {reward_name} {mean:.3f} ± {half:.3f} (95% CI [{low:.3f}, {high:.3f}]"
              + (f", Student t clipped to the range of {reward_name} [{bounds[0]}, {bounds[1]}]"
                 if clipped else "") + ")")
        if len(by_identity) > 1:
            for k, v in sorted(by_identity.items()):
                m, h = confidence(v)
                print(f"  {k}: {m:.3f} ± {h:.3f} over {len(v)} games")
        mismatches = mismatch_summary(infos)
        if mismatches is not None:
            print(mismatches)
        if film is not None:
            print(f"wrote {args.render} ({len(film.frames)} frames)")
    return 0


def _film(arbiter):
    """A film of an episode (a subscriber), its panel naming the arbiter as the recording
    logs it and replay shows it."""
    from coop_sa.view.film import Film

    return Film(chooser=built_from(arbiter)["name"])
