"""``coop-sa replay``: summarise recordings, estimate profile chains from them, or check
that they replay exactly."""

from __future__ import annotations

import json
import math
import sys
from collections import Counter, defaultdict
from pathlib import Path

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.estimation.counts import DEFAULT_LEVEL, DEFAULT_PRIOR, SUPPORTS
from coop_sa.estimation.latent import DEFAULT_BOOTSTRAP, DEFAULT_RESTARTS
from coop_sa.estimation.pipeline import EstimateOptions, estimate_model
from coop_sa.play.agents import operator_of
from coop_sa.recording.reader import (
    EpisodeLog,
    drop_duplicates,
    log_files,
    read_logs,
    replay_episode,
)
from coop_sa.stats import mean_se_ci, mean_text


def register(sub) -> None:
    p = sub.add_parser(
        "replay", help="summarise logs, or estimate profile MCs from them",
        description="Read coop-sa MCAP recordings (files, folders searched recursively, glob "
                    "patterns) and print a summary (--summary, the default), write the "
                    "estimated profile Markov chains as a model spec (--estimate OUT.toml, "
                    "with counts and intervals in OUT.estimate.json), or re-play every "
                    "episode in its game and check it matches (--verify).")
    p.add_argument("logs", nargs="+", metavar="LOGS")
    p.add_argument("--summary", action="store_true",
                   help="print episodes, steps, players and mean return (default action)")
    p.add_argument("--estimate", metavar="OUT.toml", default=None,
                   help="write the estimated chains as a TOML model spec")
    _add_estimate_options(p)
    p.add_argument("--include-incomplete", action="store_true",
                   help="also count episodes with no /episode_end (salvaged from a killed run)")
    p.add_argument("--skip-bad", action="store_true",
                   help="skip damaged files (one line each on stderr) instead of stopping")
    p.add_argument("--verify", action="store_true",
                   help="re-play every episode from its seed and actions in its recorded game "
                        "and report any difference")
    p.add_argument("--render", metavar="OUT.gif", default=None,
                   help="re-simulate one episode (--episode) and write it as a film (.gif or "
                        ".mp4): every shot's flight, every move, beside the side panel")
    p.add_argument("--episode", type=int, default=0, metavar="N",
                   help="which episode --render films, counting from 0 over the logs given "
                        "(default 0)")
    p.add_argument("--fps", type=float, default=15,
                   help="frames per simulated second of the --render film (default 15)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def _add_estimate_options(p) -> None:
    """The options of ``--estimate``: prior, support, level, template, hidden and EM ones."""
    p.add_argument("--prior", type=float, default=DEFAULT_PRIOR,
                   help=f"symmetric Dirichlet prior per row entry (default {DEFAULT_PRIOR})")
    p.add_argument("--support", choices=SUPPORTS, default="observed",
                   help="row support of the prior: successors observed from that state "
                        "under any operator ('observed', default) or every state ('all')")
    p.add_argument("--level", type=float, default=DEFAULT_LEVEL,
                   help=f"interval level (default {DEFAULT_LEVEL})")
    p.add_argument("--template", metavar="SPEC", default=None,
                   help="a model spec whose states, rewards and dynamics are kept; only its "
                        "performance rows with data are replaced by estimates")
    p.add_argument("--hidden", action="append", metavar="OPERATOR", default=None,
                   help="operator to mark hidden in the estimated spec (repeatable; default: "
                        "every operator seen in more than one profile)")
    p.add_argument("--game", metavar="NAME", default=None,
                   help="use only the episodes of this game (required when the logs hold "
                        "more than one)")
    p.add_argument("--latent", action="append", metavar="AGENT=K", default=[],
                   help="learn this operator's hidden profile chain by EM with K profiles "
                        "(or AGENT=label1,label2,...), ignoring any profiles in the log; "
                        "repeatable")
    p.add_argument("--em-seed", type=int, default=0,
                   help="seed of the EM restarts and the bootstrap (default 0)")
    p.add_argument("--restarts", type=int, default=DEFAULT_RESTARTS,
                   help=f"EM restarts (default {DEFAULT_RESTARTS})")
    p.add_argument("--bootstrap", type=int, default=DEFAULT_BOOTSTRAP,
                   help=f"bootstrap resamples for the EM intervals (default "
                        f"{DEFAULT_BOOTSTRAP}; 0: no intervals)")
    p.add_argument("--rate", action="append", metavar="NAME=FROM>TO[,FROM>TO...]", default=[],
                   help="report the pooled probability of these transitions per operator "
                        "profile, e.g. a UAV photo success; repeatable")
    p.add_argument("--report", metavar="OUT.json", default=None,
                   help="where the JSON report goes (default: OUT.estimate.json beside the "
                        "spec)")


def _mean_se(values: list[float]) -> tuple[float, float | None]:
    """The mean and its standard error (None below two values: JSON has no nan)."""
    stats = mean_se_ci(values)
    return stats["mean"], stats["se"] if stats["n"] > 1 else None


def _player(ep: EpisodeLog, op: str, prof) -> str:
    """``human=uav-human(normal)``: operator, the policy it was built from, profile."""
    policy = next((o.get("policy") for o in ep.header.get("operators", [])
                   if o.get("operator") == op), None)
    name = f"{op}={policy}" if policy else op
    return f"{name}({prof})" if prof is not None else name


def summary(episodes: list[EpisodeLog], files: int, dropped: int = 0) -> dict:
    """Episodes, steps, players and mean return, overall and per arbiter (its label, else
    the name it was built from); ``dropped`` duplicate recordings are already removed."""
    complete = [ep for ep in episodes if ep.complete]
    players: dict[str, dict] = defaultdict(lambda: {"episodes": 0, "steps": 0})
    for ep in episodes:
        seen = set()
        for op, prof in (ep.header.get("profiles") or {}).items():
            seen.add(_player(ep, op, prof))
        for key in seen:
            players[key]["episodes"] += 1
        for step in ep.operator_steps:
            op = operator_of(step["agent"])
            players[_player(ep, op, ep.profile_before(step))]["steps"] += 1
    by_arbiter: dict[str, list[float]] = defaultdict(list)
    for ep in complete:
        by_arbiter[str(ep.header.get("arbiter"))].append(ep.total_reward)
    out = {"files": files, "episodes": len(episodes), "duplicates_dropped": dropped,
           "complete": len(complete), "aborted": sum(ep.aborted for ep in episodes),
           "steps": sum(len(ep.steps) for ep in episodes),
           "rounds": sum(len(ep.operator_steps) for ep in episodes),
           "games": dict(Counter(str(ep.header.get("game")) for ep in episodes)),
           "players": dict(players), "arbiters": {}}
    if complete:
        mean, se = _mean_se([ep.total_reward for ep in complete])
        out["mean_return"], out["se_return"] = mean, se
    for name, values in by_arbiter.items():
        mean, se = _mean_se(values)
        out["arbiters"][name] = {"episodes": len(values), "mean_return": mean, "se": se}
    return out


def _print_summary(s: dict) -> None:
    aborted = f", {s['aborted']} aborted by the person" if s.get("aborted") else ""
    print(f"files {s['files']}, episodes {s['episodes']} unique ({s['complete']} complete"
          f"{aborted}, {s['duplicates_dropped']} duplicate(s) dropped), steps {s['steps']} "
          f"({s['rounds']} operator steps), games "
          + ", ".join(f"{g} x{n}" for g, n in s["games"].items()))
    if "mean_return" in s:
        se = " (SE)" if s["se_return"] is not None else ""
        print(f"mean return {_with_se(s['mean_return'], s['se_return'], s['complete'])}{se} "
              f"over {s['complete']} complete episode{'s' if s['complete'] != 1 else ''}")
    print("players (operator(profile): episodes, steps):")
    for name, v in sorted(s["players"].items()):
        print(f"  {name}: {v['episodes']} episodes, {v['steps']} steps")
    print("arbiters (episodes, mean return ± SE):")
    for name, v in sorted(s["arbiters"].items()):  # label, else the name it was built from
        print(f"  {name}: {v['episodes']} episodes, "
              f"{_with_se(v['mean_return'], v['se'], v['episodes'])}")


def _with_se(mean: float, se: float | None, n: int) -> str:
    """``-8.233 ± 0.58``, or ``-20 (no interval: 1 episode)``."""
    return mean_text(mean, se if se is not None else math.nan, n, "episode", ".4g", ".2g")


def _render(args, episodes: list[EpisodeLog]) -> None:
    """Film episode ``--episode`` through the exact replay, with the recorded beliefs."""
    from coop_sa.view.film import Film, check_output, filming_game

    check_output(args.render, args.fps)
    if not 0 <= args.episode < len(episodes):
        raise CoopSAError(f"--episode {args.episode}: the logs hold episodes 0.."
                          f"{len(episodes) - 1}")
    ep = episodes[args.episode]
    env = filming_game(str(ep.header.get("game")), ep.header.get("game_args") or {}, args.fps)
    film = Film(chooser=str(ep.header.get("arbiter", "")))
    problems = replay_episode(env, ep, subscribers=[film])
    env.close()
    if problems:
        raise CoopSAError(f"{ep.path}: episode {args.episode} does not replay exactly "
                          f"({problems[0]}); not filmed")
    out = film.save(args.render, args.fps)
    print(f"wrote {out}: episode {args.episode} ({ep.header.get('game')}, seed "
          f"{ep.header['seed']}{', aborted' if ep.aborted else ''}), {len(film.frames)} frames")


def _verify(episodes: list[EpisodeLog]) -> int:
    from coop_sa.play import registry
    bad = 0
    envs: dict = {}
    for ep in episodes:
        game = ep.header.get("game")
        args = ep.header.get("game_args") or {}
        key = (game, json.dumps(args, sort_keys=True))
        if key not in envs:
            envs[key] = registry.build("games", str(game), args)
        problems = replay_episode(envs[key], ep)
        if problems:
            bad += 1
            print(f"MISMATCH {ep.path} (seed {ep.header['seed']}): {problems[0]}"
                  + (f" (+{len(problems) - 1} more)" if len(problems) > 1 else ""))
    print(f"verified {len(episodes)} episode(s): {len(episodes) - bad} replay exactly, "
          f"{bad} differ")
    return 1 if bad else 0


def run(args) -> int:
    errors: list[str] = []
    unfinished: list[Path] = []
    files = log_files(args.logs, unfinished)
    if unfinished:
        print(f"coop-sa: note: {len(unfinished)} unfinished .part file(s) not read (a killed "
              f"run); `coop-sa logs recover FILE` salvages them, e.g. {unfinished[0]}",
              file=sys.stderr)
    episodes = read_logs(files, skip_bad=args.skip_bad, errors=errors)
    for line in errors:
        print(f"coop-sa: skipped {line}", file=sys.stderr)
    if not episodes:
        raise CoopSAError("no readable episode in the logs given")
    episodes, dropped = drop_duplicates(episodes)
    checked = episodes if args.game is None else [e for e in episodes if e.game == args.game]
    if args.summary or args.estimate or not args.verify:   # statistics: one game at a time
        episodes, other = _one_game(episodes, args.game)
    else:
        episodes, other = checked, len(episodes) - len(checked)
    if dropped and not args.json:
        print(f"note: dropped {dropped} duplicate recording(s) of the same episode id",
              file=sys.stderr)
    status = 0
    if args.render:
        _render(args, episodes)
    if args.summary or not (args.estimate or args.verify or args.render):
        s = summary(episodes, len(files), dropped)
        if other:
            s["other_games_dropped"] = other
        if args.json:
            print(json.dumps(s, indent=1))
        else:
            _print_summary(s)
    if args.estimate:
        _write_estimate(args, episodes, {"duplicates": dropped, "other_game": other})
    if args.verify:  # every game's episodes replay in their own game
        status = _verify(checked)
    return status


def _one_game(episodes: list[EpisodeLog], game: str | None) -> tuple[list[EpisodeLog], int]:
    """The episodes of ``game``; without it the logs must hold one game only."""
    games = Counter(ep.game for ep in episodes)
    if game is None:
        if len(games) > 1:
            raise ParameterError("the logs hold episodes of " + ", ".join(
                f"{g} ({n})" for g, n in sorted(games.items())) + "; pick one with --game NAME")
        return episodes, 0
    if game not in games:
        raise ParameterError(f"--game {game}: no episode of that game in the logs (games: "
                             + ", ".join(sorted(games)) + ")")
    kept = [ep for ep in episodes if ep.game == game]
    return kept, len(episodes) - len(kept)


def parse_latent(items: list[str]) -> dict[str, list[str]]:
    """``["human_0=2"]`` -> {"human": ["profile0", "profile1"]}; labels may be given."""
    out: dict[str, list[str]] = {}
    for item in items:
        agent, sep, value = item.partition("=")
        if not sep or not agent.strip() or not value.strip():
            raise ParameterError(f"--latent {item!r}: expected AGENT=K or AGENT=label,label")
        value = value.strip()
        if value.isdigit():
            if int(value) < 1:
                raise ParameterError(f"--latent {item!r}: K must be >= 1")
            labels = [f"profile{k}" for k in range(int(value))]
        else:
            labels = [v.strip() for v in value.split(",")]
            if not all(labels) or len(set(labels)) != len(labels):
                raise ParameterError(f"--latent {item!r}: labels must be distinct and "
                                     "non-empty")
        out[operator_of(agent.strip())] = labels
    return out


def parse_rates(items: list[str]) -> dict[str, list[tuple[str, str]]]:
    """``["photo=A>B,C>D"]`` -> {"photo": [("A", "B"), ("C", "D")]}."""
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        pairs = [tuple(p.split(">", 1)) for p in value.split(",") if p]
        if not sep or not name or not pairs or any(len(p) != 2 for p in pairs):
            raise ParameterError(f"--rate {item!r}: expected NAME=FROM>TO[,FROM>TO...]")
        out[name] = [(a.strip(), b.strip()) for a, b in pairs]
    return out


def _write_estimate(args, episodes: list[EpisodeLog], dropped: dict[str, int]) -> None:
    """``--estimate``: the estimation pipeline (``coop_sa.estimation.pipeline``) on the
    episodes, its spec and report written, what it found printed."""
    from tqdm import tqdm

    from coop_sa.formalism.spec import load_spec
    latent = parse_latent(args.latent)
    bar = tqdm(total=(args.restarts + max(args.bootstrap, 0)) * len(latent),
               desc="EM restarts and bootstrap", unit="fit", file=sys.stderr,
               disable=not latent or None)
    out = Path(args.estimate)
    side = Path(args.report) if args.report else out.with_suffix(".estimate.json")
    template = load_spec(args.template) if args.template else None
    options = EstimateOptions(
        prior=args.prior, level=args.level, support=args.support,
        include_incomplete=args.include_incomplete, latent=latent,
        em={"seed": args.em_seed, "restarts": args.restarts,
            "bootstrap_samples": args.bootstrap, "progress": lambda: bar.update()},
        template=template, template_name=args.template, hidden=args.hidden,
        name=None if template else out.stem, rates=parse_rates(args.rate),
        report_name=side.name)
    model = estimate_model(episodes, options, dropped)
    bar.close()
    model.write(out, side)
    est = model.estimate
    for note in est.notes:
        print(f"note: {note}")
    _print_dynamics(est)
    print(f"wrote {out} and {side}: {len(est.chains)} (operator, profile) chain(s) over "
          f"{len(est.states)} states from {est.episodes} episodes ("
          f"{est.skipped_incomplete} incomplete skipped, {dropped['duplicates']} duplicates "
          f"and {dropped['other_game']} of other games dropped); rewards from {model.rewards}")


def _print_dynamics(est) -> None:
    """One line per profile transition of every operator with more than one profile."""
    for op, dyn in est.dynamics.items():
        if len(dyn.profiles) < 2:
            continue
        how = "EM" if dyn.method == "em" else "labels"
        init = ", ".join(f"{p} {v:.3f}" for p, v in zip(dyn.profiles, dyn.initial, strict=True))
        print(f"{op} ({how}): initial {init}")
        for mode in ("active", "dormant"):
            m, lo, hi = dyn.matrices[mode], dyn.lower[mode], dyn.upper[mode]
            cells = [f"{a}->{b} {m[i, j]:.4f} [{lo[i, j]:.4f}, {hi[i, j]:.4f}]"
                     for i, a in enumerate(dyn.profiles) for j, b in enumerate(dyn.profiles)
                     if i != j]
            print(f"  {mode}: " + "; ".join(cells))
