"""From recorded episodes to a model spec and its report, in one pipeline.

``coop-sa replay --estimate`` and the Angry Birds experiment (``games/angry_birds``) both go
through ``estimate_model``: the episodes de-duplicated by episode id
(``coop_sa.recording.reader.drop_duplicates``), counted (``coop_sa.estimation.counts``),
every (operator, profile) chain estimated (Dirichlet posterior means; EM for ``latent``
operators, ``coop_sa.estimation.latent``), put into an SASystem (from the logs, or into a
``template``), and described by a JSON report (counts, intervals, rewards, what was dropped,
the requested pooled ``rates``). ``EstimatedModel.write`` writes the spec and the report and
reads the spec back.

With a template, a performance row the logs have no transition for keeps the template's row,
unless ``EstimateOptions.fallback`` asks for pooled data first (``Fallback``).
"""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import CoopSAError
from coop_sa.estimation.counts import (
    DEFAULT_LEVEL,
    DEFAULT_PRIOR,
    INTERVAL_METHOD,
    Estimate,
    count_transitions,
    pooled_rate,
)
from coop_sa.estimation.dynamics import dirichlet_rows
from coop_sa.estimation.estimate import estimate
from coop_sa.formalism.sa_system import SASystem
from coop_sa.formalism.spec import dumps_spec, load_spec
from coop_sa.recording.reader import EpisodeLog, drop_duplicates


@dataclass(frozen=True)
class Fallback:
    """The rule for a template row (operator, profile, state) the logs never left from: the
    Dirichlet posterior mean of that state's transitions by the operator's profiles pooled,
    else by every operator pooled, else the template's own row (reported as ``kept``).
    ``states``: the rows the rule covers (default every state; terminal ones never)."""

    states: Sequence[str] | None = None
    kept: str = "template"


@dataclass(frozen=True)
class EstimateOptions:
    """What ``estimate_model`` estimates and how it describes it.

    ``prior``, ``level``, ``support``, ``latent``, ``em``: as ``coop_sa.estimation.estimate``;
    ``include_incomplete``: count episodes without an end (salvaged from a killed run);
    ``template``: a system whose states, rewards and structure are kept (named
    ``template_name`` in the header, e.g. its path); ``fallback``: fill its rows without data
    (``Fallback``); ``hidden``: operators to mark hidden (default: those seen in more than one
    profile); ``name``: the system's name (default ``estimated``, with a template
    ``TEMPLATE[estimated]``); ``rates``: name -> transitions whose pooled probability the
    report gives per profile (``pooled_rate``); ``header``: the spec's comment header
    (default: how it was estimated); ``report_name``: the report's file name, which the spec
    and its header then name.
    """

    prior: float = DEFAULT_PRIOR
    level: float = DEFAULT_LEVEL
    support: str = "observed"
    include_incomplete: bool = False
    latent: Mapping[str, list[str]] = field(default_factory=dict)
    em: Mapping[str, Any] = field(default_factory=dict)
    template: SASystem | None = None
    template_name: str | None = None
    fallback: Fallback | None = None
    hidden: Sequence[str] | None = None
    name: str | None = None
    rates: Mapping[str, Sequence[tuple[str, str]]] = field(default_factory=dict)
    header: str | None = None
    report_name: str | None = None


@dataclass
class EstimatedModel:
    """The estimate, the system built from it, its spec header and JSON report."""

    system: SASystem
    estimate: Estimate
    report: dict[str, Any]
    header: str
    episodes: list[EpisodeLog]        # the unique episodes it was estimated from
    duplicates: int                   # recordings dropped as copies of the same episode
    fallback: dict[str, list[str]]    # "operator/profile" -> "state <- source" (``Fallback``)
    rewards: str                      # where the rewards come from

    def spec_text(self) -> str:
        return dumps_spec(self.system, header=self.header)

    def write(self, spec: str | Path, report: str | Path) -> None:
        """Write the spec and the report (folders made as needed) and read the spec back."""
        spec, report = Path(spec), Path(report)
        try:
            spec.parent.mkdir(parents=True, exist_ok=True)
            spec.write_text(self.spec_text(), encoding="utf-8")
            report.parent.mkdir(parents=True, exist_ok=True)
            report.write_text(json.dumps(self.report, indent=1) + "\n", encoding="utf-8")
        except OSError as exc:
            raise CoopSAError(f"cannot write {spec}: {exc.strerror}") from None
        load_spec(spec)  # what we wrote must read back


def estimate_model(episodes: Sequence[EpisodeLog], options: EstimateOptions | None = None,
                   dropped: Mapping[str, int] | None = None) -> EstimatedModel:
    """Estimate an SA system from ``episodes`` (see the module docstring). ``dropped``: what
    the caller already left out (e.g. ``{"duplicates": 3, "other_game": 10}``), reported in
    ``report["dropped"]`` with this pipeline's own duplicates and incomplete episodes."""
    o = options or EstimateOptions()
    unique, duplicates = drop_duplicates(episodes)
    counts = count_transitions(unique, include_incomplete=o.include_incomplete)
    est = estimate(counts, prior=o.prior, level=o.level, support=o.support,
                   latent=dict(o.latent), em=dict(o.em))
    template = copy.deepcopy(o.template) if o.template is not None else None
    filled = (fill_rows(est, template, o.fallback)
              if template is not None and o.fallback is not None else {})
    system = est.to_system(template=template, hidden=o.hidden, name=o.name or "estimated")
    if template is not None and o.name:
        system.name = o.name
    if o.report_name:
        system.meta["estimate"] = {**system.meta.get("estimate", {}), "table": o.report_name}
    where = (f"template {o.template_name or template.name}" if template is not None
             else "the logged step rewards")
    report = est.to_json()
    report["rewards"] = f"from {where}"
    gone = dict(dropped or {})
    gone["duplicates"] = gone.get("duplicates", 0) + duplicates
    report["dropped"] = {**gone, "incomplete": est.skipped_incomplete}
    for op, entry in report["operators"].items():
        entry["episodes"] = est.episodes
        if o.rates:
            entry["rates"] = {name: pooled_rate(est, op, pairs) for name, pairs in o.rates.items()}
    if o.fallback is not None:
        report["fallback_rows"] = filled
    header = o.header if o.header is not None else _header(est, where, o)
    return EstimatedModel(system=system, estimate=est, report=report, header=header,
                          episodes=unique, duplicates=duplicates, fallback=filled,
                          rewards=where)


def _header(est: Estimate, where: str, o: EstimateOptions) -> str:
    latent = list(o.latent)
    return (f"Estimated by coop-sa replay from {est.episodes} episode(s), "
            f"{est.transitions} operator transitions; rewards from {where}.\n"
            f"Posterior mean under a symmetric Dirichlet({est.prior}) prior over each row's "
            f"{est.support} support"
            + (f"; EM for {', '.join(latent)}" if latent else "")
            + f";\ncounts and {est.level:.0%} intervals ({INTERVAL_METHOD}"
            + ("; bootstrap for EM" if latent else "") + ")"
            + (f" are in {o.report_name}." if o.report_name else " are in its report."))


def fill_rows(est: Estimate, template: SASystem, fallback: Fallback) -> dict[str, list[str]]:
    """Apply ``fallback`` to ``template`` in place: each non-terminal row of ``fallback.states``
    whose (operator, profile) never left that state in the logs becomes the posterior mean of
    the state's pooled transitions (that operator's profiles, else every operator) over the
    estimate's support. Returns, per ``operator/profile``, ``"state <- operator|all|kept"``.
    Rows with data are the estimate's own (``Estimate.to_system`` puts them in)."""
    tst = list(template.env_states)
    if not est.chains or any(s not in tst for s in est.states):
        return {}   # nothing to pool, or states the template lacks (to_system says which)
    pos = [tst.index(s) for s in est.states]
    n = len(tst)

    def full(m: np.ndarray) -> np.ndarray:
        out = np.zeros((n, n))
        out[np.ix_(pos, pos)] = m
        return out

    support = full(next(iter(est.chains.values())).support.astype(float)) > 0
    counts = {k: full(c.counts) for k, c in est.chains.items()}
    none = np.zeros((n, n))
    pooled_all = sum(counts.values(), none)
    covered = set(tst if fallback.states is None else fallback.states)
    filled: dict[str, list[str]] = {}
    for op in template.operators:
        pools = {"operator": sum((counts.get((op.name, p), none) for p in op.profiles), none),
                 "all": pooled_all}
        for j, prof in enumerate(op.profiles):
            own = counts.get((op.name, prof), none)
            for s in range(n):
                if template.terminal[s] or own[s].sum() > 0 or tst[s] not in covered:
                    continue
                source = next((k for k, pool in pools.items() if pool[s].sum() > 0), None)
                if source is not None:
                    op.performance[j, s] = dirichlet_rows(pools[source][s:s + 1],
                                                          support[s:s + 1], est.prior,
                                                          est.level)[0][0]
                filled.setdefault(f"{op.name}/{prof}", []).append(
                    f"{tst[s]} <- {source or fallback.kept}")
    return filled
