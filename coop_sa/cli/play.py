"""``coop-sa play GAME``: play games with an arbiter and operators, print the mean ± 95% CI
of the game's metric (``coop_sa.play.metric``: UAV petrol, Angry Birds pigs killed).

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

from coop_sa.cli.record_options import add_record_arguments, recorder_from_args
from coop_sa.errors import ParameterError, SessionAborted
from coop_sa.limits import seed_argument
from coop_sa.play import registry
from coop_sa.play.episode import mismatch_summary
from coop_sa.play.metric import episode_metric, game_metric, metric_name
from coop_sa.play.players import draw_players, player_rng
from coop_sa.play.provenance import built_from
from coop_sa.recording.recorder import run_recorded
from coop_sa.stats import mean_ci, mean_text

ALIASES = {"known": "known_0", "unknown": "unknown_0"}


def register(sub) -> None:
    p = sub.add_parser(
        "play", help="play a game with an arbiter and operators; mean result with 95%% CI",
        description="Play GAMES episodes of GAME (seeds SEED, SEED+1, ...) with the given "
                    "arbiter and operators and print the mean of the game's metric (UAV: "
                    "petrol; Angry Birds: pigs killed; else the team reward) with a 95% "
                    "confidence interval. See docs/angry_birds.md and docs/uav.md.")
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
    p.add_argument("--level-set", metavar="SET",
                   help="shipped level set (game argument level_set=SET; Angry Birds: easy, "
                        "the game's default, or competition)")
    p.add_argument("--metric", metavar="KEY",
                   help="what to report: 'return' (the team reward) or a key of the game's "
                        "episode_info(), as a tournament's [run] metric (default: the game's "
                        "own, e.g. petrol for uav, else return)")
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


def _value(text: str, what: str = "") -> Any:
    """A KEY=VALUE flag's value: JSON if it parses (numbers, true, lists), else the text.
    NaN and infinities are refused (JSON's ``NaN``/``Infinity`` would otherwise pass)."""
    try:
        value = json.loads(text)
    except json.JSONDecodeError:
        return text
    if not _finite(value):
        raise ParameterError(f"{what or 'value'} {text!r}: numbers must be finite")
    return value


def _finite(value: Any) -> bool:
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    return True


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
    takes_fps = True
    if args.render:
        from coop_sa.view.film import check_filmable, check_output

        check_output(args.render, fps or 15)
        takes_fps = check_filmable(args.game, game_kwargs)   # False: it has no frame rate
    if (fps or args.render) and takes_fps:
        view["fps"] = fps or (30 if view.get("render_mode") == "human" else 15)
    return view


def bounded(mean: float, half: float, bounds) -> tuple[float, float]:
    """The interval mean +- half, clipped to the metric's ``(low, high)`` range if the game
    declares one (``metadata["reward_bounds"]``): no interval claims impossible values (nan,
    no interval, stays nan)."""
    low, high = mean - half, mean + half
    if not math.isfinite(half):
        return low, high
    if bounds is not None:
        low, high = max(low, float(bounds[0])), min(high, float(bounds[1]))
    return low, high


def _operator_choices(args) -> dict[str, list[str]]:
    """Agent -> the operator names given for it (``--known``, ``--unknown``, ``--op``)."""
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
    return choices


def _pools(args, agents: list[str], choices: dict[str, list[str]],
           game_kwargs: dict[str, Any]) -> dict[str, list[Any]]:
    """Agent -> its operators, one per name given (each name built once, with its
    ``--op-arg``s), in the order given: what ``draw_players`` draws from."""
    unknown_agents = sorted(set(choices) - set(agents))
    if unknown_agents:
        raise ParameterError(f"game {args.game!r} has no operator agent "
                             f"{', '.join(unknown_agents)}; its operators are "
                             f"{', '.join(agents)}")
    missing = [a for a in agents if a not in choices]
    if missing:
        raise ParameterError(f"no operator for {', '.join(missing)} (use --op AGENT=NAME"
                             + (" or --known/--unknown" if set(missing) & set(ALIASES.values())
                                else "") + ")")
    op_kwargs: dict[str, dict[str, Any]] = {a: {} for a in agents}
    for key, value in _pairs(args.op_arg, "--op-arg"):
        agent, dot, arg = key.partition(".")
        if not dot or agent not in op_kwargs:
            raise ParameterError(f"--op-arg {key!r}: expected AGENT.KEY with AGENT one of "
                                 f"{', '.join(agents)}")
        op_kwargs[agent][arg] = _value(value, f"--op-arg {agent}.{arg}")
    built = {a: {n: registry.build("operators", n, op_kwargs[a], game_kwargs)
                 for n in choices[a]} for a in agents}
    return {a: [built[a][n] for n in choices[a]] for a in agents}


def _game_kwargs(args) -> dict[str, Any]:
    """The game's keyword arguments: ``--game-arg`` values, then ``--level``/``--level-set``."""
    kwargs = {k: _value(v, f"--game-arg {k}") for k, v in _pairs(args.game_arg, "--game-arg")}
    if args.level:
        kwargs["level"] = args.level
    if args.level_set:
        kwargs["level_set"] = args.level_set
    return kwargs


def run(args) -> int:
    from tqdm import tqdm

    if args.games < 1:
        raise ParameterError(f"--games must be >= 1, got {args.games}")
    if os.getcwd() not in sys.path:    # a user's own module:Class may sit in the cwd
        sys.path.append(os.getcwd())
    game_kwargs = _game_kwargs(args)
    choices = _operator_choices(args)
    view = _view_kwargs(args, game_kwargs, choices)
    env = registry.build("games", args.game, {**game_kwargs, **view})
    agents = list(env.possible_agents)
    pools = _pools(args, agents[1:], choices, game_kwargs)
    arbiter_kwargs = {k: _value(v, f"--arbiter-arg {k}")
                      for k, v in _pairs(args.arbiter_arg, "--arbiter-arg")}
    arbiter = registry.build("arbiters", args.arbiter, arbiter_kwargs, game_kwargs)
    recorder = recorder_from_args(args, game=args.game, game_args=game_kwargs,
                                  meta={"command": "play"})
    metric = args.metric or game_metric(env)
    draw = player_rng(args.seed)
    totals: list[float] = []
    values: list[float] = []
    infos: list[dict] = []
    film = None
    by_identity: dict[str, list[float]] = {}
    bar = tqdm(range(args.games), desc=f"play {args.game}", unit="game", file=sys.stderr,
               disable=True if args.no_progress or view.get("render_mode") == "human"
               else None)
    try:
        for i in bar:
            seed = args.seed + i
            lineup = draw_players(pools, choices, draw)
            operators, players, options = lineup.operators, lineup.players, lineup.options()
            filming = args.render and i == 0
            if filming:
                film = _film(arbiter)
            if view.get("render_mode") != "human" and hasattr(env.unwrapped, "film_shots"):
                env.unwrapped.film_shots = filming   # only a film shows them
            result = run_recorded(recorder, env, arbiter, operators, seed, options=options,
                                  subscribers=(film,) if filming else ())
            totals.append(result.total_reward)
            values.append(episode_metric(result, metric, args.game))
            infos.append(result.info)
            key = ",".join(f"{a}={players[a]}" for a in agents[1:])
            by_identity.setdefault(key, []).append(values[-1])
    except SessionAborted:
        return _aborted(args, env, recorder, len(totals))
    env.close()
    if recorder is not None:
        recorder.close()
    if film is not None:
        film.save(args.render, view.get("fps", args.fps or 15))
    summary = _summary(args, env, choices, metric, totals, values, infos, by_identity)
    if args.json:
        print(json.dumps(summary))
    else:
        _print_summary(args, summary, choices, infos)
        if film is not None:
            print(f"wrote {args.render} ({len(film.frames)} frames)")
    return 0


def _aborted(args, env, recorder, finished: int) -> int:
    """The person closed the window: say where the episode in flight went; exit 0."""
    env.close()
    where = "not recorded (--no-record)"
    if recorder is not None:
        kept = recorder.episodes_written > finished   # else it quit at a reset
        recorder.close()
        where = (f"recorded as aborted in {recorder.last_path}" if kept else
                 "had not started (nothing to record)")
    print(f"coop-sa: the window was closed: episode {finished} (seed "
          f"{args.seed + finished}) {where}; {finished} finished before it")
    return 0


def _or_null(x: float) -> float | None:
    """JSON has no nan: an interval that does not exist (one game) is null."""
    return x if math.isfinite(x) else None


def _summary(args, env, choices: dict[str, list[str]], metric: str, totals: list[float],
             values: list[float], infos: list[dict], by_identity: dict[str, list[float]]
             ) -> dict[str, Any]:
    """The run's summary (``--json`` prints it): the metric's mean and 95% CI (clipped to the
    game's reward bounds when the metric is the return), per drawn players too."""
    metadata = getattr(env.unwrapped, "metadata", {})
    name = metric_name(env, metric)
    bounds = metadata.get("reward_bounds") if metric == "return" else None
    mean, _, half = mean_ci(values)
    low, high = bounded(mean, half, bounds)
    groups = {}
    for k, v in by_identity.items():
        m, _, h = mean_ci(v)
        groups[k] = {"games": len(v), "mean": m, "ci95": _or_null(h)}
    return {"game": args.game, "arbiter": args.arbiter, "operators": choices,
            "games": len(values), "seed": args.seed, "metric": metric, "metric_name": name,
            "mean_reward": mean_ci(totals)[0],
            f"mean_{name}": mean, "ci95": _or_null(half), "ci95_low": _or_null(low),
            "ci95_high": _or_null(high), "bounds": list(bounds) if bounds else None,
            "rewards": totals, "values": values,
            "model_mismatches": [i.get("model_mismatches") for i in infos],
            "by_players": groups}


def _print_summary(args, s: dict[str, Any], choices: dict[str, list[str]],
                   infos: list[dict]) -> None:
    name, n, mean = s["metric_name"], s["games"], s[f"mean_{s['metric_name']}"]
    print(f"{args.game}: arbiter {args.arbiter}, "
          + ", ".join(f"{a}={'|'.join(names)}" for a, names in choices.items())
          + f", {n} games from seed {args.seed}")
    half = s["ci95"] if s["ci95"] is not None else math.nan
    line = f"mean {name} {mean_text(mean, half, n)}"
    if s["ci95"] is not None:
        low, high, bounds = s["ci95_low"], s["ci95_high"], s["bounds"]
        clipped = (low, high) != (mean - half, mean + half)
        line += (f" (95% CI [{low:.3f}, {high:.3f}]"
                 + (f", Student t clipped to the range of {name} [{bounds[0]}, {bounds[1]}]"
                    if clipped else "") + ")")
    print(line)
    if len(s["by_players"]) > 1:
        for k, v in sorted(s["by_players"].items()):
            h = v["ci95"] if v["ci95"] is not None else math.nan
            print(f"  {k}: {mean_text(v['mean'], h, v['games'])}"
                  + (f" over {v['games']} games" if v["games"] > 1 else ""))
    mismatches = mismatch_summary(infos)
    if mismatches is not None:
        print(mismatches)


def _film(arbiter):
    """A film of an episode (a subscriber), its panel naming the arbiter as the recording
    logs it and replay shows it."""
    from coop_sa.view.film import Film

    return Film(chooser=built_from(arbiter)["name"])
