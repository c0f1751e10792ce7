"""The episode store: a JSONL file, one finished episode per line, appended as results come.

The first line is a header naming the tournament and the fingerprint of its config, so a
store is never resumed by a different tournament. A run killed mid-write leaves at most a
partial last line; opening the store cuts it off, and the episodes it held are run again.
Each appended batch is flushed and fsync'ed before the runner counts it as done.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import CoopSAError
from coop_sa.tournament.config import TournamentConfig, cell_key

FORMAT = 1
Key = tuple[str, str, int]


def record_key(record: dict[str, Any]) -> Key:
    return cell_key(record["cell"]), record["arbiter"], int(record["seed"])


def _plain(value: Any) -> Any:
    """JSON for what games put in episode_info(): numpy scalars and arrays included."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, set | frozenset | tuple):
        return list(value)
    return str(value)


def dumps(record: dict[str, Any]) -> str:
    return json.dumps(record, default=_plain, separators=(",", ":"))


class EpisodeStore:
    """Read what a store holds, and append batches durably."""

    def __init__(self, path: Path, config: TournamentConfig):
        self.path = Path(path)
        self.header = {"coop_sa_tournament": FORMAT, "name": config.name,
                       "fingerprint": config.fingerprint()}

    def load(self) -> dict[Key, dict[str, Any]]:
        """Every finished episode in the store (creating it, with its header, if new)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if not self.path.exists():
            self.path.touch()
        self._cut_partial_line()
        records: dict[Key, dict[str, Any]] = {}
        with self.path.open("r", encoding="utf-8") as fh:
            lines = fh.read().splitlines()
        if not lines:
            self._append_lines([json.dumps(self.header)])
            return records
        try:
            header = json.loads(lines[0])
        except json.JSONDecodeError:
            header = None
        if not isinstance(header, dict) or "coop_sa_tournament" not in header:
            raise CoopSAError(f"{self.path}: not a coop-sa tournament store (bad first line)")
        if header.get("fingerprint") != self.header["fingerprint"]:
            raise CoopSAError(
                f"{self.path}: holds results of another config (tournament "
                f"{header.get('name')!r}, fingerprint {header.get('fingerprint')}, this config "
                f"has {self.header['fingerprint']}); use another --out or delete the store")
        for number, line in enumerate(lines[1:], start=2):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                key = record_key(record)
            except (json.JSONDecodeError, KeyError, TypeError, ValueError):
                raise CoopSAError(f"{self.path}:{number}: corrupt record") from None
            records.setdefault(key, record)
        return records

    def append(self, records: list[dict[str, Any]]) -> list[dict[str, Any]]:
        """Append a batch (one write, then flush and fsync); return the records as stored,
        so that a fresh run and a resumed one hold exactly the same values."""
        lines = [dumps(r) for r in records]
        self._append_lines(lines)
        return [json.loads(line) for line in lines]

    def _append_lines(self, lines: list[str]) -> None:
        if not lines:
            return
        with self.path.open("a", encoding="utf-8") as fh:
            fh.write("".join(line + "\n" for line in lines))
            fh.flush()
            os.fsync(fh.fileno())

    def _cut_partial_line(self) -> None:
        """Drop a last line without its newline (what a kill during a write leaves)."""
        with self.path.open("rb+") as fh:
            data = fh.read()
            if not data or data.endswith(b"\n"):
                return
            fh.truncate(data.rfind(b"\n") + 1)
            fh.flush()
            os.fsync(fh.fileno())
