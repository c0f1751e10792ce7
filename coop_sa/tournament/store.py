"""The episode store: a JSONL file, one finished episode per line, appended as results come.

The first line is a header naming the tournament, the fingerprint of its config and the
code that played it (package version and git commit of the planners and games), so a store
is never resumed by a different tournament or, unless asked, by different code. A run
killed mid-write leaves at most a partial last line; opening the store cuts it off, and the
episodes it held are run again. Each appended batch is flushed and fsync'ed before the
runner counts it as done. While a run writes a store it holds an exclusive lock on
``NAME.lock`` beside it (``fcntl.flock``, released by the kernel if the run dies), so two
runs never write one store.
"""

from __future__ import annotations

import fcntl
import json
import os
import uuid
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import CoopSAError
from coop_sa.play.provenance import code_identity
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


def _code_text(code: Any) -> str:
    if not isinstance(code, dict):
        return "unrecorded code"
    commit = code.get("commit")
    return f"coop-sa {code.get('coop_sa')}" + (f" at {commit[:18]}" if commit else "")


class StoreLock:
    """An exclusive ``flock`` on ``STORE.lock``; the file names the holder's PID."""

    def __init__(self, store: Path):
        self.path = store.with_name(store.name + ".lock")
        self.fh: Any = None

    def acquire(self, wait: bool = False) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            fh = open(self.path, "a+", encoding="utf-8")  # noqa: SIM115 - closed by release
        except OSError as exc:
            raise CoopSAError(f"{self.path}: cannot create the store's lock file: "
                              f"{exc.strerror}") from None
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "unknown"
            fh.close()
            raise CoopSAError(f"{self.path.with_suffix('')}: another run (pid {holder}) is "
                              "writing this store; wait for it to end, pass --wait, or use "
                              "another --out") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        self.fh = fh

    def release(self) -> None:
        if self.fh is not None:
            fh, self.fh = self.fh, None
            fcntl.flock(fh, fcntl.LOCK_UN)
            fh.close()


class EpisodeStore:
    """Read what a store holds, and append batches durably."""

    def __init__(self, path: Path, config: TournamentConfig, allow_other_code: bool = False):
        self.path = Path(path)
        self.allow_other_code = allow_other_code
        self.header = {"coop_sa_tournament": FORMAT, "name": config.name,
                       "fingerprint": config.fingerprint(), "code": code_identity(),
                       "store_id": uuid.uuid4().hex}

    def load(self) -> dict[Key, dict[str, Any]]:
        """Every finished episode in the store (creating it, with its header, if new). A store
        that holds only a header (a run that stopped before its first episode) is started
        afresh, whatever config or code wrote it."""
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            if not self.path.exists():
                self.path.touch()
            data = self._cut_partial_line()
        except OSError as exc:
            raise CoopSAError(f"{self.path}: cannot open the store for writing: "
                              f"{exc.strerror}") from None
        records: dict[Key, dict[str, Any]] = {}
        try:
            lines = data.decode("utf-8").splitlines()
        except UnicodeDecodeError as exc:
            raise CoopSAError(f"{self.path}: not a coop-sa tournament store (not UTF-8 text "
                              f"at byte {exc.start})") from None
        if not lines:
            self._write_header()
            return records
        try:
            header = json.loads(lines[0])
        except json.JSONDecodeError:
            header = None
        if not isinstance(header, dict) or "coop_sa_tournament" not in header:
            raise CoopSAError(f"{self.path}: not a coop-sa tournament store (bad first line)")
        if not any(line.strip() for line in lines[1:]):   # a header and nothing else
            self._write_header()
            return records
        if header.get("fingerprint") != self.header["fingerprint"]:
            raise CoopSAError(
                f"{self.path}: holds results of another config (tournament "
                f"{header.get('name')!r}, fingerprint {header.get('fingerprint')}, this config "
                f"has {self.header['fingerprint']}); use another --out or delete the store")
        if header.get("code") != self.header["code"] and not self.allow_other_code:
            raise CoopSAError(
                f"{self.path}: made by other code ({_code_text(header.get('code'))}; this is "
                f"{_code_text(self.header['code'])}); start fresh with another --out or "
                "delete the store, or pass --allow-other-code to resume it anyway")
        self.header["store_id"] = header.get("store_id") or self.header["store_id"]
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
        self._write_lines(lines)
        return [json.loads(line) for line in lines]

    def _write_header(self) -> None:
        """Start the store afresh: this run's header line alone."""
        self._write_lines([json.dumps(self.header)], mode="w")

    def _write_lines(self, lines: list[str], mode: str = "a") -> None:
        """Append ``lines`` (``mode="w"``: replace the content with them) in one write, then
        flush and fsync."""
        if not lines:
            return
        try:
            with self.path.open(mode, encoding="utf-8") as fh:
                fh.write("".join(line + "\n" for line in lines))
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise CoopSAError(f"{self.path}: cannot write the store: {exc.strerror}") from None

    def _cut_partial_line(self) -> bytes:
        """Drop a last line without its newline (what a kill during a write leaves); return
        what the store holds then."""
        with self.path.open("rb+") as fh:
            data = fh.read()
            if not data or data.endswith(b"\n"):
                return data
            data = data[:data.rfind(b"\n") + 1]
            fh.truncate(len(data))
            fh.flush()
            os.fsync(fh.fileno())
            return data
