"""Tournament configs: which game, which parameter sweep, which operators and arbiters.

A config is a TOML file (format in docs/tournament.md) or the same structure as a dict. It
is validated whole before anything runs, and every game, operator and arbiter name is
resolved through ``coop_sa.play.registry``, so a typo fails at once with a line that names it.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from coop_sa.errors import SpecError
from coop_sa.formalism.spec import check_keys, expect_table
from coop_sa.limits import MAX_SPEC_BYTES, check_name, read_user_text, safe_name
from coop_sa.play import registry

_TOP_KEYS = {"name", "description", "game", "game_params", "sweep", "operators", "arbiters",
             "run"}
_RUN_KEYS = {"episodes", "seed", "metric", "baseline", "batch"}
# Columns of the summary rows; a sweep parameter may not take one of these names.
RESERVED_CELL_KEYS = {"arbiter", "seed", "runs", "mean", "std", "ci95", "diff_runs",
                      "diff_mean", "diff_ci95", "p_value"}


@dataclass(frozen=True)
class PlayerSpec:
    """An operator or arbiter: a registry name and the keyword arguments for its factory."""

    name: str
    kwargs: dict[str, Any] = field(default_factory=dict)

    def key(self) -> str:
        return json.dumps([self.name, self.kwargs], sort_keys=True, default=str)


@dataclass(frozen=True)
class TournamentConfig:
    """A validated tournament. ``raw`` is the dict it was read from (sent to the workers)."""

    name: str
    game: str
    game_params: dict[str, Any]
    sweep: dict[str, list]
    operators: dict[str, list[PlayerSpec]]   # agent -> one spec, or several (a sweep)
    arbiters: dict[str, PlayerSpec]          # label -> spec, in config order
    episodes: int
    seed: int
    metric: str
    baseline: str
    batch: int | None
    raw: dict[str, Any]
    source: str = "<config>"

    @property
    def swept_operators(self) -> list[str]:
        """Agents whose operator identity is swept; they become columns of a cell."""
        return [agent for agent, specs in self.operators.items() if len(specs) > 1]

    @property
    def cell_keys(self) -> list[str]:
        return list(self.sweep) + self.swept_operators

    @property
    def seeds(self) -> range:
        """The same seeds in every cell and for every arbiter (common random numbers)."""
        return range(self.seed, self.seed + self.episodes)

    def cells(self) -> list[dict[str, Any]]:
        """The cartesian product of the sweep and the swept operator identities, in order."""
        axes = [self.sweep[k] for k in self.sweep]
        axes += [[s.name for s in self.operators[a]] for a in self.swept_operators]
        return [dict(zip(self.cell_keys, combo, strict=True))
                for combo in itertools.product(*axes)]

    def cell_game_params(self, cell: dict[str, Any]) -> dict[str, Any]:
        """The game parameters of one cell: ``[game_params]`` with the sweep values merged in."""
        params = copy.deepcopy(self.game_params)
        params.update({k: copy.deepcopy(cell[k]) for k in self.sweep})
        return params

    def cell_operators(self, cell: dict[str, Any]) -> dict[str, PlayerSpec]:
        """The operator spec of every agent in one cell."""
        chosen = {}
        for agent, specs in self.operators.items():
            if len(specs) == 1:
                chosen[agent] = specs[0]
            else:
                chosen[agent] = next(s for s in specs if s.name == cell[agent])
        return chosen

    def fingerprint(self) -> str:
        """What the stored results depend on (not the episode count, so a run can be extended)."""
        what = {"game": self.game, "game_params": self.game_params, "sweep": self.sweep,
                "operators": {a: [[s.name, s.kwargs] for s in v]
                              for a, v in self.operators.items()},
                "arbiters": {k: [s.name, s.kwargs] for k, s in self.arbiters.items()},
                "seed": self.seed, "metric": self.metric}
        text = json.dumps(what, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def with_episodes(self, episodes: int) -> TournamentConfig:
        """The same tournament with another number of episodes per cell and arbiter."""
        raw = copy.deepcopy(self.raw)
        raw.setdefault("run", {})["episodes"] = episodes
        return load_config(raw, source=self.source)


def cell_key(cell: dict[str, Any]) -> str:
    """A canonical string for a cell (the store's key)."""
    return json.dumps(cell, sort_keys=True, default=str)


def _int(value: Any, where: str, minimum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(f"{where}: expected an integer, got {value!r}")
    if minimum is not None and value < minimum:
        raise SpecError(f"{where}: must be >= {minimum}, got {value}")
    return value


def _resolve(group: str, name: str, where: str) -> None:
    """Fail now, with the config's location, if a name does not resolve."""
    from coop_sa.errors import PluginError

    try:
        registry.resolve(group, name)
    except PluginError as exc:
        raise PluginError(f"{where}: {exc}") from None


def _player(value: Any, where: str, group: str, allow_list: bool) -> list[PlayerSpec]:
    """``"name"``, ``["a", "b"]`` or ``{name = ..., **kwargs}`` (name a list if allowed)."""
    if isinstance(value, str | list):
        value = {"name": value}
    table = expect_table(value, where)
    if "name" not in table:
        raise SpecError(f"{where}: missing 'name' (the {group[:-1]}'s registry name)")
    names = table["name"]
    kwargs = {k: v for k, v in table.items() if k != "name"}
    if isinstance(names, list):
        if not allow_list:
            raise SpecError(f"{where}: 'name' must be one string, got a list {names!r}")
        if not names:
            raise SpecError(f"{where}: empty sweep of {group}: give at least one name")
        if len(set(map(str, names))) != len(names):
            raise SpecError(f"{where}: repeated name in {names!r}")
    else:
        names = [names]
    specs = []
    for n in names:
        if not isinstance(n, str) or not n:
            raise SpecError(f"{where}: a {group[:-1]} name must be a non-empty string, got {n!r}")
        _resolve(group, n, where)
        specs.append(PlayerSpec(n, copy.deepcopy(kwargs)))
    return specs


def _read_raw(path_or_dict: str | Path | dict[str, Any],
              source: str | None) -> tuple[dict[str, Any], str]:
    """The config as a fresh dict, and the name its errors start with."""
    if isinstance(path_or_dict, dict):
        return copy.deepcopy(path_or_dict), source or "<config>"
    path = Path(path_or_dict)
    src = source or str(path)
    text = read_user_text(path, "tournament config", MAX_SPEC_BYTES, SpecError)
    try:
        return tomllib.loads(text), src
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{src}: not valid TOML: {exc}") from None


def _name_and_game(raw: dict[str, Any], src: str) -> tuple[str, str]:
    """The tournament's name (default: the file's stem) and its game, resolved now."""
    if "name" in raw:   # it names the recordings' folder: nothing outside it is touched
        name = check_name(raw["name"], f"{src}: 'name'", SpecError)
    else:
        name = safe_name(Path(src).stem) if src != "<config>" else "tournament"
    if "game" not in raw:
        raise SpecError(f"{src}: missing 'game' (a registry name or package.module:Name)")
    game = raw["game"]
    if not isinstance(game, str) or not game:
        raise SpecError(f"{src}: 'game' must be a non-empty string, got {game!r}")
    _resolve("games", game, f"{src}: game")
    return name, game


def _sweep(raw: dict[str, Any], src: str) -> dict[str, list]:
    """``[sweep]``: each game parameter's non-empty list of distinct values."""
    sweep_raw = expect_table(raw.get("sweep", {}), f"{src}: [sweep]")
    sweep: dict[str, list] = {}
    for key, values in sweep_raw.items():
        where = f"{src}: [sweep] {key}"
        if not isinstance(values, list):
            raise SpecError(f"{where}: a sweep must be a list of values, got {values!r} "
                            f"(put a fixed value in [game_params])")
        if not values:
            raise SpecError(f"{where}: empty sweep: give at least one value")
        keys = [json.dumps(v, sort_keys=True, default=str) for v in values]
        if len(set(keys)) != len(keys):
            raise SpecError(f"{where}: repeated value in {values!r}")
        if key in RESERVED_CELL_KEYS:
            raise SpecError(f"{where}: {key!r} is reserved; rename the parameter")
        sweep[key] = copy.deepcopy(values)
    return sweep


def _operators(raw: dict[str, Any], sweep: dict[str, list],
               src: str) -> dict[str, list[PlayerSpec]]:
    """``[operators]``: each agent's operator (or a sweep of them, not named like a parameter)."""
    ops_raw = expect_table(raw.get("operators", {}), f"{src}: [operators]")
    operators = {agent: _player(spec, f"{src}: [operators] {agent}", "operators", True)
                 for agent, spec in ops_raw.items()}
    clash = sorted(set(sweep) & {a for a, s in operators.items() if len(s) > 1})
    if clash:
        raise SpecError(f"{src}: {clash} is both a sweep parameter and a swept operator agent")
    return operators


def _arbiters(raw: dict[str, Any], src: str) -> dict[str, PlayerSpec]:
    """``[arbiters]``: at least one, label -> spec in config order."""
    arb_raw = expect_table(raw.get("arbiters", {}), f"{src}: [arbiters]")
    if not arb_raw:
        raise SpecError(f"{src}: [arbiters] is empty: give at least one arbiter")
    return {label: _player(spec, f"{src}: [arbiters] {label}", "arbiters", False)[0]
            for label, spec in arb_raw.items()}


def _run(raw: dict[str, Any], arbiters: dict[str, PlayerSpec],
         src: str) -> tuple[int, int, str, str, int | None]:
    """``[run]``: (episodes, seed, metric, baseline, batch), with their defaults."""
    run = expect_table(raw.get("run", {}), f"{src}: [run]")
    check_keys(run, _RUN_KEYS, f"{src}: [run]")
    episodes = _int(run.get("episodes", 100), f"{src}: [run] episodes", 1)
    seed = _int(run.get("seed", 0), f"{src}: [run] seed", 0)
    metric = run.get("metric", "return")
    if not isinstance(metric, str) or not metric:
        raise SpecError(f"{src}: [run] metric must be a key of episode_info() or 'return', "
                        f"got {metric!r}")
    baseline = run.get("baseline", next(iter(arbiters)))
    if baseline not in arbiters:
        raise SpecError(f"{src}: [run] baseline {baseline!r} is not among the arbiters "
                        f"{list(arbiters)}")
    batch = run.get("batch")
    if batch is not None:
        batch = _int(batch, f"{src}: [run] batch", 1)
    return episodes, seed, metric, baseline, batch


def load_config(path_or_dict: str | Path | dict[str, Any],
                source: str | None = None) -> TournamentConfig:
    """Read and validate a tournament config (a TOML path or an equivalent dict)."""
    raw, src = _read_raw(path_or_dict, source)
    check_keys(raw, _TOP_KEYS, src)
    name, game = _name_and_game(raw, src)
    game_params = copy.deepcopy(expect_table(raw.get("game_params", {}), f"{src}: [game_params]"))
    sweep = _sweep(raw, src)
    operators = _operators(raw, sweep, src)
    arbiters = _arbiters(raw, src)
    episodes, seed, metric, baseline, batch = _run(raw, arbiters, src)
    return TournamentConfig(name=name, game=game, game_params=game_params, sweep=sweep,
                            operators=operators, arbiters=arbiters, episodes=episodes,
                            seed=seed, metric=metric, baseline=baseline, batch=batch, raw=raw,
                            source=src)
