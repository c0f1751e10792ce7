"""The paper's Angry Birds experiment (section 5.2, Figures 7-8), top to bottom.

(a) ``record_solo``: N games of each player alone (known as ``known_0`` under always-known;
    random and greedy as ``unknown_0`` under always-unknown), recorded to MCAP;
(b) ``estimate_model``: the profile MCs over (birds left, pigs left) estimated from those
    logs by the pipeline ``coop-sa replay --estimate`` uses (``coop_sa.estimation.pipeline``;
    known: one profile; unknown: hidden profiles random and greedy, prior 0.5/0.5), written
    as a model spec (TOML) and its counts/intervals JSON report;
(c) ``build_models``: what the estimated model predicts (``planners.analysis``: exact SA-MOMDP,
    merged-MDP policy, oracle, each player alone);
(d) ``evaluate``: N games per unknown identity under MOMDP-POMCP, MDP-VI, the exact MOMDP
    policy, the oracle and each player alone, through the tournament runner (common random
    numbers: seed i draws the same level for every arbiter), recorded;
(e) ``figure_tables`` / ``plot_figures``: mean pigs killed +- SE and 95% CI per arbiter for
    unknown = random, greedy and the 50/50 mix, paired CIs, figure7.png and figure8.png.

``run_experiment`` does all of it; ``coop-sa reproduce angry-birds`` calls it. Training
(solo) games use seeds from ``SOLO_SEED`` on, evaluation games seeds from 0, so the model is
never scored on the games it was estimated from.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import time
import tomllib
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.estimation import pipeline
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play import registry
from coop_sa.recording.recorder import DEFAULT_DIR
from coop_sa.stats import mean_se_ci, paired_p_value
from games.angry_birds import levels
from planners.analysis import format_analysis

BIRDS, PIGS = 5, 6
IDENTITIES = ("random", "greedy")
SOLO_SEED = 100_000
DEFAULT_GAMES, QUICK_GAMES = 150, 20
CONFIG = Path(__file__).resolve().parent / "configs" / "angry_birds_figures.toml"
PRIOR = 0.5
MIX = "mixed"
SA_ARBITERS = ("momdp", "mdp", "exact", "oracle")
ALONE = ("known", "unknown")
PAPER = {"known": 3.73, "unknown": 3.86, "mdp": 4.32, "momdp": 4.51}
# the sets `coop-sa reproduce angry-birds --level-set` offers (read through the registry)
# and its default; the game's own default is levels.DEFAULT_LEVEL_SET
LEVEL_SETS, DEFAULT_LEVEL_SET = levels.LEVEL_SETS, levels.EXPERIMENT_LEVEL_SET


def label(birds: int, pigs: int) -> str:
    """The game's abstract state label (``raw_env.abstract_state``)."""
    return f"b{birds}p{pigs}"


def unknown_player(game_params: dict | None = None, **kwargs: Any):
    """The ``unknown_0`` operator a tournament cell asks for: the player named by the game
    parameter ``unknown_identity`` (so the game, and an oracle, know the true identity)."""
    identity = (game_params or {}).get("unknown_identity")
    if identity is None:
        raise ParameterError("unknown_player needs the game parameter unknown_identity "
                             "(e.g. random or greedy)")
    return registry.resolve("operators", identity)(**kwargs)


def oracle_arbiter(spec: str, game_params: dict | None = None, **kwargs: Any):
    """The oracle, told the unknown's true identity by the cell's ``unknown_identity`` too
    (``profiles=``), besides the game that ``attach_privileged(env)`` hands it."""
    from planners import model_arbiters

    identity = (game_params or {}).get("unknown_identity")
    profiles = {"unknown": identity} if identity is not None else None
    return model_arbiters.oracle_arbiter(spec=spec, profiles=profiles, **kwargs)


# (c) the model skeleton ---------------------------------------------------------------
def template_system(birds: int = BIRDS, pigs: int = PIGS,
                    identities: tuple[str, ...] = IDENTITIES) -> SASystem:
    """Every (birds, pigs) state, terminal when either runs out, reward = pigs killed by a
    shot (a transition reward), known (one profile) and unknown (hidden ``identities``,
    uniform prior). Performance rows are "no pig killed" until data replaces them."""
    states = [label(b, p) for b in range(birds, -1, -1) for p in range(pigs, -1, -1)]
    idx = {s: i for i, s in enumerate(states)}
    n = len(states)
    terminal = np.array([b == 0 or p == 0 for b in range(birds, -1, -1)
                         for p in range(pigs, -1, -1)])
    reward = np.zeros((n, n))
    miss = np.zeros((n, n))
    for b in range(1, birds + 1):
        for p in range(1, pigs + 1):
            s = idx[label(b, p)]
            miss[s, idx[label(b - 1, p)]] = 1.0
            for q in range(p + 1):
                reward[s, idx[label(b - 1, q)]] = p - q
    known = OperatorModel("known", ("known",), miss[None].copy(), np.ones(1), hidden=False)
    unknown = OperatorModel("unknown", tuple(identities),
                            np.repeat(miss[None], len(identities), axis=0),
                            np.full(len(identities), 1 / len(identities)), hidden=True)
    return SASystem(env_states=tuple(states), initial_env=idx[label(birds, pigs)],
                    operators=[known, unknown], terminal=terminal, transition_reward=reward,
                    name="angry-birds")


# (a) recording the players alone ------------------------------------------------------
def _base_config(path: Path = CONFIG) -> dict:
    try:
        return tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ParameterError(f"{path}: no such config file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{path}: not valid TOML: {exc}") from None


def solo_configs(games: int, base: dict | None = None,
                 level_set: str = DEFAULT_LEVEL_SET) -> dict[str, dict]:
    """Tournament configs of the solo games: known alone; random and greedy alone."""
    base = copy.deepcopy(base or _base_config())
    common = {"game": base["game"], "game_params": {**base.get("game_params", {}),
                                                     "level_set": level_set}}
    known = {**common, "name": "angry-birds-solo-known",
             "operators": {"known_0": "known", "unknown_0": "random"},
             "arbiters": {"known": "always-known"},
             "run": {"episodes": games, "seed": SOLO_SEED, "metric": "return"}}
    unknown = {**common, "name": "angry-birds-solo-unknown",
               "sweep": {"unknown_identity": list(IDENTITIES)},
               "operators": {"known_0": "known",
                             "unknown_0": "games.angry_birds.experiment:unknown_player"},
               "arbiters": {"unknown": "always-unknown"},
               "run": {"episodes": games, "seed": SOLO_SEED, "metric": "return"}}
    return {"known": known, "unknown": unknown}


def record_solo(out: Path, logs: Path, games: int, workers: int | None,
                progress: bool = True, level_set: str = DEFAULT_LEVEL_SET) -> list[dict]:
    """(a) Play and record the solo games; returns their tournament records."""
    from coop_sa.tournament import run_tournament

    records = []
    for tag, raw in solo_configs(games, level_set=level_set).items():
        records += run_tournament(raw, out / f"solo-{tag}.jsonl", workers=workers,
                                  progress=progress, record=logs / f"solo-{tag}")
    return records


def solo_episodes(logs: Path, games: int) -> list:
    """The complete solo episodes in ``logs`` for the seeds the config asks for (a resumed or
    repeated run's copies of an episode are dropped by the estimation pipeline)."""
    from coop_sa.recording.reader import read_logs

    seeds = range(SOLO_SEED, SOLO_SEED + games)
    paths = [p for p in (logs / "solo-known", logs / "solo-unknown") if p.exists()]
    if not paths:
        raise ParameterError(f"no solo recordings under {logs}/solo-*; they are needed to "
                             "estimate the model (delete the solo-*.jsonl stores to replay)")
    return [ep for ep in sorted(read_logs(paths), key=lambda e: e.path)
            if ep.complete and ep.header.get("seed") in seeds]


# (b) estimation -------------------------------------------------------------------------
HEADER = ("Angry Birds SA system estimated from recorded solo games "
          "(coop-sa reproduce angry-birds).\nStates b<birds>p<pigs>; reward = pigs killed.")


def estimate_model(episodes: list, prior: float = PRIOR) -> pipeline.EstimatedModel:
    """(b) The SA system with the estimated chains (``coop_sa.estimation.pipeline``, into
    ``template_system()``). A row with data is the Dirichlet posterior mean of its own counts;
    a reachable row (operator, profile, state) without data takes the posterior of that
    operator's pooled profiles, else of every operator pooled, else "no pig killed"
    (``fallback``: which rows, and from what)."""
    template = template_system()
    start = template.env_states[template.initial_env]
    # states with every bird left other than the start can never be reached
    reachable = [s for s in template.env_states
                 if not (s.startswith(f"b{BIRDS}p") and s != start)]
    model = pipeline.estimate_model(episodes, pipeline.EstimateOptions(
        prior=prior, template=template,
        fallback=pipeline.Fallback(states=reachable, kept="miss"),
        name="angry-birds-estimated", header=HEADER))
    expected = {("known", "known")} | {("unknown", i) for i in IDENTITIES}
    missing = sorted(expected - set(model.estimate.chains))
    if missing:
        raise ParameterError(f"the solo logs have no transitions of {missing}")
    return model


def build_models(system: SASystem) -> dict[str, Any]:
    """(c) What the estimated model predicts: the analysis table (``planners.analysis``:
    exact SA-MOMDP, merged-MDP policy in the MOMDP, oracle, each player alone) for the 50/50
    prior, and the merged-MDP policy and each player alone per true identity."""
    from planners.analysis import analyze
    from planners.exact import evaluate_policy
    from planners.value_iteration import value_iteration

    analysis = analyze(system)
    momdp = system.to_momdp()
    mdp = system.merged().to_mdp()
    vi = value_iteration(mdp)
    per_identity = {}
    for h, hl in enumerate(momdp.hidden_labels):
        one = momdp.with_initial_hidden(h)
        per_identity[hl] = {"mdp_policy": evaluate_policy(one, lambda x, b, t: vi.action(x, t)),
                            **{f"always-{momdp.action_labels[a]}": evaluate_policy(
                                one, lambda x, b, t, a=a: a) for a in range(momdp.n_actions)}}
    return {"analysis": analysis,
            "predicted": {**analysis.to_json(), "per_identity": per_identity,
                          "mdp_policy": {mdp.obs_labels[x]: mdp.action_labels[int(a)]
                                         for x, a in enumerate(vi.policy) if a >= 0}}}


# (d) evaluation ---------------------------------------------------------------------------
def evaluation_config(spec: Path, games: int, base: dict | None = None,
                      level_set: str = DEFAULT_LEVEL_SET) -> dict:
    """The shipped Figure 7-8 config with every arbiter's ``spec`` set to the estimated model,
    ``games`` per cell and arbiter, on the named level set."""
    raw = copy.deepcopy(base or _base_config())
    raw["game_params"] = {**raw.get("game_params", {}), "level_set": level_set}
    for name, arb in raw.get("arbiters", {}).items():
        if isinstance(arb, dict) and "spec" in arb:
            arb["spec"] = str(spec)
        raw["arbiters"][name] = arb
    raw.setdefault("run", {})["episodes"] = games
    return raw


def evaluate(spec: Path, out: Path, games: int, workers: int | None,
             record: Path | None, progress: bool = True,
             level_set: str = DEFAULT_LEVEL_SET) -> tuple[Any, list]:
    """(d) Play the evaluation tournament; the store's name carries the model's hash, so a
    re-estimated model is never scored with stale episodes."""
    from coop_sa.tournament import load_config, run_tournament

    digest = hashlib.sha256(Path(spec).read_bytes()).hexdigest()[:10]
    config = load_config(evaluation_config(spec, games, level_set=level_set),
                         source=str(CONFIG))
    records = run_tournament(config, out / f"evaluation-{digest}.jsonl", workers=workers,
                             progress=progress, record=record)
    return config, records


# (e) tables and figures ------------------------------------------------------------------
def _by_seed(records: list[dict]) -> dict[tuple[str, str], dict[int, float]]:
    out: dict[tuple[str, str], dict[int, float]] = {}
    for r in records:
        out.setdefault((r["arbiter"], r["cell"]["unknown_identity"]), {})[int(r["seed"])] = \
            float(r["metric"])
    return out


def _series(table, arbiter: str, identity: str) -> dict[int, float]:
    """Pigs per seed; for the 50/50 mix the average of the two identities' games of that seed
    (an unbiased estimate of the mix's mean, paired across arbiters by seed)."""
    if identity != MIX:
        return table.get((arbiter, identity), {})
    parts = [table.get((arbiter, i), {}) for i in IDENTITIES]
    seeds = set.intersection(*(set(p) for p in parts)) if parts else set()
    return {s: float(np.mean([p[s] for p in parts])) for s in sorted(seeds)}


def figure_tables(records: list[dict], arbiters: list[str]) -> tuple[list[dict], list[dict]]:
    """Per (identity, arbiter): mean pigs +- SE and 95% CI; and paired differences: MOMDP vs
    MDP, and each SA arbiter vs each player alone (same seeds = same levels)."""
    table = _by_seed(records)
    idents = list(IDENTITIES) + [MIX]
    rows = []
    for ident in idents:
        for arb in arbiters:
            vals = _series(table, arb, ident)
            if vals:
                rows.append({"unknown": ident, "arbiter": arb,
                             **mean_se_ci(list(vals.values()))})
    pairs = [("momdp", "mdp")] + [(a, b) for a in SA_ARBITERS for b in ALONE]
    pairs += [("oracle", "momdp"), ("exact", "momdp"), ("oracle", "exact")]
    comps = []
    for ident in idents:
        for a, b in pairs:
            if a not in arbiters or b not in arbiters:
                continue
            va, vb = _series(table, a, ident), _series(table, b, ident)
            seeds = sorted(set(va) & set(vb))
            if len(seeds) < 2:
                continue
            d = [va[s] - vb[s] for s in seeds]
            c = mean_se_ci(d)
            comps.append({"unknown": ident, "a": a, "b": b, "n": c["n"], "diff": c["mean"],
                          "se": c["se"], "ci95": c["ci95"], "lo": c["lo"], "hi": c["hi"],
                          "p_value": paired_p_value(d),
                          "significant": bool(math.isfinite(c["ci95"])
                                              and (c["lo"] > 0 or c["hi"] < 0))})
    return rows, comps


def _bars(ax, rows: list[dict], groups: list[str], arbiters: list[str], names: dict,
          colors: dict) -> None:
    width = 0.8 / len(arbiters)
    for k, arb in enumerate(arbiters):
        xs, ys, es = [], [], []
        for g, ident in enumerate(groups):
            r = next((r for r in rows if r["unknown"] == ident and r["arbiter"] == arb), None)
            if r is not None:
                xs.append(g + (k - (len(arbiters) - 1) / 2) * width)
                ys.append(r["mean"])
                es.append(r["ci95"] if math.isfinite(r["ci95"]) else 0.0)
        ax.bar(xs, ys, width * 0.95, yerr=es, capsize=3, label=names[arb], color=colors[arb])
    ax.set_xticks(range(len(groups)), [f"unknown = {g}" if g != MIX else "50/50 mix"
                                       for g in groups])
    ax.set_ylabel("pigs killed per game (mean +- 95% CI)")
    ax.set_ylim(0, PIGS)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small", loc="upper left")


def plot_figures(rows: list[dict], out: Path, games: int) -> tuple[Path, Path]:
    """figure7.png (each player alone and the SA-MOMDP) and figure8.png (MDP vs MOMDP)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = list(IDENTITIES) + [MIX]
    names = {"known": "known alone", "unknown": "unknown alone", "momdp": "SA-MOMDP (POMCP)",
             "mdp": "SA-MDP (VI)", "exact": "SA-MOMDP (exact)", "oracle": "oracle"}
    colors = {"known": "tab:blue", "unknown": "tab:orange", "momdp": "tab:red",
              "mdp": "black", "exact": "salmon", "oracle": "tab:gray"}
    paths = []
    for fig_no, arbs, title in (
            (7, ["known", "unknown", "momdp"], "Figure 7: pigs killed by each agent"),
            (8, ["mdp", "momdp"], "Figure 8: SA-MDP vs SA-MOMDP policy")):
        present = [a for a in arbs if any(r["arbiter"] == a for r in rows)]
        fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
        _bars(ax, rows, groups, present, names, colors)
        ax.set_title(f"{title} ({games} games per identity)")
        fig.tight_layout()
        path = out / f"figure{fig_no}.png"
        fig.savefig(path, format="png")
        plt.close(fig)
        paths.append(path)
    return paths[0], paths[1]


def belief_summary(folder: Path, arbiters: tuple[str, ...] = ("momdp", "exact")) -> dict:
    """From the recorded evaluation games: the belief the MOMDP arbiters put on the unknown's
    true identity after each shot it took (how fast the hidden identity is learnt)."""
    from coop_sa.recording.reader import read_logs

    found: dict[str, dict[str, list[list[float]]]] = {}
    for ep in read_logs([folder]):
        meta = ep.header.get("meta", {})
        arb = meta.get("arbiter_label")
        ident = (meta.get("cell") or {}).get("unknown_identity")
        if arb not in arbiters or ident is None or not ep.complete:
            continue
        key = f"unknown={ident}"
        trace = [float(b["belief"].get(key, math.nan)) for b in ep.beliefs if b["step"] >= 0]
        found.setdefault(arb, {}).setdefault(ident, []).append(trace)
    out: dict[str, Any] = {}
    for arb, by in found.items():
        for ident, traces in by.items():
            longest = max(map(len, traces), default=0)
            means = [float(np.mean([t[k] for t in traces if len(t) > k]))
                     for k in range(longest)]
            out.setdefault(arb, {})[ident] = {
                "games": len(traces), "mean_after_shot": means,
                "mean_final": float(np.mean([t[-1] if t else 0.5 for t in traces]))}
    return out


def _write_csv(rows: list[dict], path: Path) -> None:
    import csv

    cols: list[str] = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)


def format_report(rows: list[dict], comps: list[dict]) -> str:
    lines = ["mean pigs killed per game (+- SE, 95% CI)",
             f"{'unknown':8} {'arbiter':8} {'n':>4}  {'mean':>6} {'SE':>6}  95% CI"]
    for r in rows:
        lines.append(f"{r['unknown']:8} {r['arbiter']:8} {r['n']:4d}  {r['mean']:6.3f} "
                     f"{r['se']:6.3f}  [{r['lo']:.3f}, {r['hi']:.3f}]")
    lines += ["", "paired differences a - b (same seeds, same levels), mean and 95% CI",
              f"{'unknown':8} {'a - b':18} {'n':>4}  {'diff':>7}  95% CI"]
    for c in comps:
        mark = " *" if c["significant"] else ""
        lines.append(f"{c['unknown']:8} {c['a'] + ' - ' + c['b']:18} {c['n']:4d}  "
                     f"{c['diff']:+7.3f}  [{c['lo']:+.3f}, {c['hi']:+.3f}]{mark}")
    lines.append("(* = the 95% CI excludes 0)")
    return "\n".join(lines)


def run_experiment(out: Path, games: int = DEFAULT_GAMES, workers: int | None = None,
                   record: Path | None = Path(DEFAULT_DIR), progress: bool = True,
                   level_set: str = DEFAULT_LEVEL_SET) -> dict:
    """(a)-(e) end to end; returns the summary written to ``out/results.json``.

    ``record``: folder of the evaluation recordings (None: not recorded). The solo games are
    always recorded (the model is estimated from them): under ``record``, or ``out/logs``.
    """
    if games < 2:
        raise ParameterError(f"games must be >= 2 (a CI needs two), got {games}")
    levels.check_level_set(level_set, ParameterError)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    logs = (Path(record) if record is not None else out / "logs") / f"reproduce-{out.name}"
    t0 = time.perf_counter()
    record_solo(out, logs, games, workers, progress, level_set)
    t_solo = time.perf_counter() - t0
    model = estimate_model(solo_episodes(logs, games))
    spec_path, est_path = out / "angry_birds_model.toml", out / "angry_birds_estimate.json"
    model.write(spec_path, est_path)
    models = build_models(model.system)
    t_model = time.perf_counter() - t0 - t_solo
    config, records = evaluate(spec_path, out, games, workers,
                               logs / "evaluation" if record is not None else None, progress,
                               level_set)
    t_eval = time.perf_counter() - t0 - t_solo - t_model
    arbiters = list(config.arbiters)
    rows, comps = figure_tables(records, arbiters)
    _write_csv(rows, out / "figures.csv")
    _write_csv(comps, out / "comparisons.csv")
    fig7, fig8 = plot_figures(rows, out, games)
    beliefs = belief_summary(logs / "evaluation") if record is not None else {}
    solo_games = Counter(ep.header["meta"]["arbiter_label"] + "/" + str(
        ep.header["meta"]["cell"].get("unknown_identity", "known")) for ep in model.episodes)
    summary = {"games": games, "level_set": level_set, "arbiters": arbiters, "rows": rows,
               "comparisons": comps, "analysis": format_analysis(models["analysis"]),
               "predicted": {k: v for k, v in models["predicted"].items()},
               "paper": PAPER, "solo_games": dict(solo_games),
               "belief_on_true_identity": beliefs, "fallback_rows": model.fallback,
               "model": str(spec_path), "estimate": str(est_path),
               "figures": [str(fig7), str(fig8)], "logs": str(logs),
               "seconds": {"solo": t_solo, "model": t_model, "evaluation": t_eval,
                           "total": time.perf_counter() - t0}}
    (out / "results.json").write_text(json.dumps(summary, indent=1, default=float) + "\n",
                                      encoding="utf-8")
    return summary
