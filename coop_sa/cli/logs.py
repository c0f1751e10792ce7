"""``coop-sa logs``: check recordings (``info``) and salvage files a killed run left
(``recover``). Every problem with a file is one line, never a traceback."""

from __future__ import annotations

import sys
from collections import Counter

from coop_sa.recording.format import LogError
from coop_sa.recording.reader import log_files, read_log
from coop_sa.recording.recovery import recover, salvage


def register(sub) -> None:
    p = sub.add_parser("logs", help="check or recover MCAP recordings",
                       description="Check coop-sa MCAP recordings, or rewrite a file without a "
                                   "footer (a killed run) into a valid one.")
    cmds = p.add_subparsers(dest="logs_command", metavar="ACTION", required=True)
    r = cmds.add_parser("recover", help="rewrite a footerless file with every complete chunk",
                        description="Rewrite FILE, which has no footer (the writer was "
                                    "killed) or a damaged tail, into a valid MCAP file holding "
                                    "every complete chunk. A '.NAME.mcap.part' file is written "
                                    "to NAME.mcap (and removed); any other file is rewritten "
                                    "in place.")
    r.add_argument("file", metavar="FILE")
    r.add_argument("-o", "--output", metavar="OUT", default=None,
                   help="write the recovered file here instead")
    r.add_argument("--force", action="store_true",
                   help="rewrite even a file that is already complete")
    r.set_defaults(func=run_recover)
    i = cmds.add_parser("info", help="one line per file: episodes, steps, messages, damage",
                        description="Read each file with CRC checks and print one line: "
                                    "episodes (complete), steps and messages per channel, or "
                                    "what is wrong with it. Exit status 2 if any file is bad.")
    i.add_argument("files", nargs="+", metavar="LOGS",
                   help="MCAP files, folders (searched recursively) or glob patterns")
    i.set_defaults(func=run_info)


def run_recover(args) -> int:
    report = recover(args.file, args.output, force=args.force)
    print(report.line())
    return 0


def run_info(args) -> int:
    bad = 0
    for path in log_files(args.files):
        try:
            episodes = read_log(path)
        except LogError as exc:
            bad += 1
            try:
                found = salvage(path)
            except LogError:
                found = None
            hint = (f" ({len(found.messages)} messages in {found.chunks} complete chunks "
                    "are recoverable)" if found is not None and found.messages else "")
            print(f"BAD  {exc}{hint}")
            continue
        complete = sum(ep.complete for ep in episodes)
        steps = sum(len(ep.steps) for ep in episodes)
        beliefs = sum(len(ep.beliefs) for ep in episodes)
        games = Counter(ep.header.get("game") for ep in episodes)
        print(f"OK   {path}: {len(episodes)} episode(s) ({complete} complete), {steps} steps, "
              f"{beliefs} beliefs, game {', '.join(map(str, games))}")
    if bad:
        print(f"coop-sa: {bad} bad file(s)", file=sys.stderr)
        return 2
    return 0
