"""The recording options of a command that plays episodes (``--record``, ``--no-record``,
``--record-per``, ``--foxglove``) and the recorder they ask for."""

from __future__ import annotations

import argparse

from coop_sa.recording.recorder import DEFAULT_DIR, PER, EpisodeRecorder


def add_record_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--record DIR`` (default ``logs``) and ``--no-record`` to a command."""
    group = parser.add_argument_group("recording")
    group.add_argument("--record", metavar="DIR", default=DEFAULT_DIR,
                       help=f"folder for the MCAP recordings (default: {DEFAULT_DIR}/)")
    group.add_argument("--no-record", action="store_true",
                       help="do not record the episodes")
    group.add_argument("--foxglove", action="store_true",
                       help="also record channels for Foxglove's viewer: the scene of every "
                            "step (foxglove.SceneUpdate) and the belief as a plot")
    group.add_argument("--record-per", choices=PER, default="episode",
                       help="one MCAP file per episode or one per run and process (default "
                            "for this command: %(default)s)")


def recorder_from_args(args: argparse.Namespace, game: str, game_args: dict | None = None,
                       meta: dict | None = None, run: str | None = None
                       ) -> EpisodeRecorder | None:
    """The recorder the parsed ``--record`` / ``--no-record`` options ask for (None: off)."""
    if getattr(args, "no_record", False):
        return None
    return EpisodeRecorder(directory=getattr(args, "record", DEFAULT_DIR), game=game,
                           game_args=dict(game_args or {}), meta=dict(meta or {}), run=run,
                           per=getattr(args, "record_per", "episode"),
                           foxglove=getattr(args, "foxglove", False))
