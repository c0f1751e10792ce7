"""Wall time of the full-scale Figure 6 run (13 n_f x 5000 runs x {MDP, MOMDP-POMCP}) and its
split between planning and simulation. Prints JSON lines.

By default it plays a fraction (``--runs``, default 250 of the 5000 episodes per n_f) of the
shipped config's MDP and MOMDP arbiters on all 13 n_f values and extrapolates linearly to 5000
(per-episode cost does not depend on the seed; the one-off per-worker model builds are
amortised over more episodes at full scale, so the extrapolation is an upper bound). Use
``--runs 5000`` for the real thing. Timings on a loaded machine are pessimistic.

    .venv/bin/python benchmarks/uav_reproduce.py [--runs N] [--workers W] [--arbiters mdp,momdp]
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
import tomllib
from pathlib import Path

from coop_sa.tournament import load_config, run_tournament, timing
from games.uav.experiment import CONFIG

FULL_RUNS = 5000


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=250)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--arbiters", default="mdp,momdp")
    ap.add_argument("--nf", default="1-13")
    args = ap.parse_args()
    raw = tomllib.loads(CONFIG.read_text(encoding="utf-8"))
    keep = args.arbiters.split(",")
    raw["arbiters"] = {k: v for k, v in raw["arbiters"].items() if k in keep}
    lo, _, hi = args.nf.partition("-")
    raw["sweep"]["n_f"] = list(range(int(lo), int(hi or lo) + 1))
    raw["run"]["episodes"] = args.runs
    config = load_config(raw)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        records = run_tournament(config, Path(tmp) / "episodes.jsonl", workers=args.workers,
                                 progress=False)
        wall = time.perf_counter() - start
    split = timing(records)
    scale = FULL_RUNS / args.runs
    for label, t in split.items():
        print(json.dumps({"arbiter": label, "episodes": t["episodes"],
                          "plan_seconds": round(t["plan_seconds"], 2),
                          "sim_seconds": round(t["sim_seconds"], 2),
                          "plan_ms_per_episode": round(1e3 * t["plan_seconds"] / t["episodes"], 3),
                          "sim_ms_per_episode": round(1e3 * t["sim_seconds"] / t["episodes"], 3)}))
    print(json.dumps({"benchmark": "uav_reproduce", "n_f": raw["sweep"]["n_f"],
                      "arbiters": keep, "runs": args.runs, "workers": args.workers,
                      "cpus": os.cpu_count(), "wall_seconds": round(wall, 1),
                      "extrapolated_full_scale_seconds": round(wall * scale, 1),
                      "target_seconds": 1200, "load_average": os.getloadavg()}))


if __name__ == "__main__":
    main()
