"""The coop-sa episode format: its version, channels, JSON schemas, columns and errors.

The writer (``coop_sa.recording.recorder`` and its storage) and the readers
(``coop_sa.recording.reader``, ``coop_sa.recording.recovery``, ``coop_sa.recording.foxglove``)
all import it, and none of them imports another for it. The layout of a file is in
``coop_sa.recording.recorder``'s docstring and ``docs/recording.md``.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import orjson

from coop_sa.errors import CoopSAError

FORMAT = "coop-sa-episode/4"   # the one format written and read
PROFILE = "coop-sa"

_STR = {"type": "string"}
_NUM = {"type": "number"}
_INT = {"type": "integer"}
_OBJ = {"type": "object"}
_ANY: dict = {}

# One belief, as the readers see it (stored in a list on ``/steps``).
_BELIEF = {
    "type": "object",
    "properties": {"step": _INT, "state": _ANY,
                   "belief": {"type": "object", "additionalProperties": _NUM}},
    "required": ["step", "belief"]}

# the columns a /steps message always holds (with the type of their items); the rest of a
# step is derived by the readers
STORED_COLUMNS = ("agent", "action", "state_after", "rewards", "decision_ns")
_COLUMN_ITEMS = {"agent": _STR, "action": _ANY, "state_before": _ANY, "state_after": _ANY,
                 "rewards": _OBJ, "decision_ns": _INT}

# topic -> (schema name, JSON schema). Required fields are the ones the readers rely on.
SCHEMAS: dict[str, tuple[str, dict]] = {
    "/episode": ("coop_sa.Episode", {
        "type": "object",
        "properties": {
            "format": _STR, "game": _STR, "game_args": _OBJ, "level": _ANY, "seed": _INT,
            "options": _ANY, "episode": _INT, "run": _STR, "agents": {"type": "array"},
            "operators": {"type": "array", "items": {"type": "object", "properties": {
                "agent": _STR, "operator": _STR, "policy": _STR, "source": _OBJ,
                "profile": _ANY}}},
            "profiles": _OBJ, "arbiter": _STR, "arbiter_name": _STR, "arbiter_label": _ANY,
            "arbiter_source": _OBJ, "episode_id": _STR, "code_version": _STR,
            "initial_state": _ANY, "start_info": _OBJ, "meta": _OBJ},
        "required": ["format", "game", "seed", "agents", "operators", "profiles",
                     "initial_state"]}),
    "/steps": ("coop_sa.Steps", {   # the steps as columns: field -> one value per step
        "type": "object",
        "properties": {
            "columns": {"type": "object", "properties": {
                k: {"type": "array", "items": _COLUMN_ITEMS[k]}
                for k in STORED_COLUMNS + ("state_before",)},
                "required": list(STORED_COLUMNS)},
            "privileged": {"type": "object", "description": "simulator truth a real log lacks",
                           "properties": {
                               "profiles_start": _OBJ,
                               "profile_changes": {"type": "array", "description":
                                                   "[step, every operator's profile after]"}}},
            "beliefs": {"type": "array", "items": _BELIEF}},
        "required": ["columns", "beliefs"]}),
    "/episode_end": ("coop_sa.EpisodeEnd", {
        "type": "object",
        "properties": {"total_reward": _NUM, "steps": _INT, "rounds": _INT,
                       "choices": {"type": "array", "items": _INT}, "info": _OBJ,
                       "terminated": {"type": "boolean"}, "truncated": {"type": "boolean"},
                       "complete": {"type": "boolean"}, "aborted": {"type": "boolean"},
                       "wall_time_s": _NUM},
        "required": ["total_reward", "steps", "rounds", "complete"]}),
}


class LogError(CoopSAError):
    """A log file is missing, truncated, corrupt or not a coop-sa recording."""


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, set | frozenset):
        return sorted(obj, key=str)
    return str(obj)


_ORJSON_OPTIONS = orjson.OPT_SERIALIZE_NUMPY


def dumps(obj: Any) -> bytes:
    """Compact JSON (orjson: the standard json module costs several times the MCAP writer).
    numpy values become plain numbers and lists; non-finite floats become null, so every
    message is valid JSON. Non-string keys (rare) take orjson's slower path, which costs
    twice as much on every message, so only when needed."""
    try:
        return orjson.dumps(obj, default=_json_default, option=_ORJSON_OPTIONS)
    except TypeError:
        return orjson.dumps(obj, default=_json_default,
                            option=_ORJSON_OPTIONS | orjson.OPT_NON_STR_KEYS)


@functools.cache
def serialised_schemas() -> dict[str, tuple[str, bytes]]:
    """``SCHEMAS`` with each schema serialised, once per process."""
    return {topic: (name, dumps(schema)) for topic, (name, schema) in SCHEMAS.items()}
