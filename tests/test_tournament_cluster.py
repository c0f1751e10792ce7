"""A tournament on a real 2-node Ray cluster (``ray start`` head + worker, loopback only).

The config names its specs by relative paths, the driver runs in another folder than the
Ray workers, and the recordings must come back to ``--out``. Tasks must run on both nodes,
and the summary must equal the process backend's; then one node's raylet is killed mid-run
and the run must still finish with the same summary. Everything started here is stopped by
PID (``ray start --block`` keeps each node's processes under one parent we own).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from coop_sa.recording.reader import read_logs
from tests.procs import alive, children, kill, name

pytest.importorskip("ray")
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
RAY = str(Path(sys.executable).with_name("ray"))
FX = "tests.tournament_fixture"
EPISODES = 60
CONFIG = f"""
name = "cluster"
game = "model"

[sweep]
spec = ["simple-k2.toml", "simple-k3.toml"]

[operators]
human_0 = "model-operator"
robot_0 = "model-operator"

[arbiters]
robot = {{ name = "planners.baselines:AlwaysArbiter", index = 1 }}
slow = {{ name = "{FX}:SlowRandom", sleep = 0.01 }}
mdp = "mdp-vi"

[run]
episodes = {EPISODES}
batch = 4
baseline = "robot"
"""
TOTAL = 2 * 3 * EPISODES


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def node_args(worker_ports: int) -> list[str]:
    return ["--num-cpus=1", "--node-ip-address=127.0.0.1", "--disable-usage-stats", "--block",
            f"--node-manager-port={free_port()}", f"--object-manager-port={free_port()}",
            f"--metrics-export-port={free_port()}",
            f"--dashboard-agent-listen-port={free_port()}",
            f"--dashboard-agent-grpc-port={free_port()}",
            f"--runtime-env-agent-port={free_port()}",
            f"--min-worker-port={worker_ports}", f"--max-worker-port={worker_ports + 49}"]


class Cluster:
    def __init__(self):
        self.temp = tempfile.mkdtemp(prefix="c12-", dir="/tmp")   # short: socket paths
        self.port = free_port()
        self.address = f"127.0.0.1:{self.port}"
        self.nodes: list[subprocess.Popen] = []
        self.seen: set[int] = set()
        base = 20000 + (self.port % 200) * 100
        self._start(["--head", f"--port={self.port}", "--include-dashboard=false",
                     f"--temp-dir={self.temp}", *node_args(base)], "head")
        self._wait(1)
        self._start([f"--address={self.address}", *node_args(base + 50)], "worker")
        self._wait(2)

    def _start(self, args: list[str], tag: str) -> None:
        log = open(Path(self.temp) / f"{tag}.log", "wb")  # noqa: SIM115 - closed with the dir
        self.nodes.append(subprocess.Popen([RAY, "start", *args], stdout=log,
                                           stderr=subprocess.STDOUT, cwd=self.temp,
                                           start_new_session=True))

    def _wait(self, n: int, seconds: float = 180) -> None:
        code = ("import ray, sys; ray.init(address=sys.argv[1], logging_level='ERROR'); "
                "print(sum(x['Alive'] for x in ray.nodes()))")
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            assert all(p.poll() is None for p in self.nodes), self.logs()
            done = subprocess.run([sys.executable, "-c", code, self.address],
                                  capture_output=True, text=True, timeout=120)
            if done.returncode == 0 and done.stdout.strip().splitlines()[-1:] == [str(n)]:
                self.remember()
                return
            time.sleep(1)
        raise AssertionError(f"the cluster did not reach {n} nodes: {self.logs()}")

    def remember(self) -> None:
        for p in self.nodes:
            self.seen.update(children(p.pid))

    def raylet(self, node: int) -> int:
        (pid,) = [c for c in children(self.nodes[node].pid) if name(c) == "raylet"]
        return pid

    def logs(self) -> str:
        return " | ".join(p.read_text(errors="replace")[-800:]
                          for p in Path(self.temp).glob("*.log"))

    def stop(self) -> None:
        self.remember()
        for p in reversed(self.nodes):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)   # ray start --block stops its node's processes
        for p in self.nodes:
            try:
                p.wait(timeout=60)
            except subprocess.TimeoutExpired:
                kill([p.pid])
                p.wait()
        time.sleep(1)
        kill([pid for pid in self.seen if alive(pid)])
        shutil.rmtree(self.temp, ignore_errors=True)


@pytest.fixture(scope="module")
def cluster():
    c = Cluster()
    yield c
    c.stop()


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """The driver's folder: the config and the specs it names by relative paths."""
    folder = tmp_path_factory.mktemp("driver")
    for k in (2, 3):
        spec = subprocess.run([sys.executable, "-m", "coop_sa.cli", "spec", "simple", "--k",
                               str(k)], capture_output=True, text=True, check=True, cwd=ROOT)
        (folder / f"simple-k{k}.toml").write_text(spec.stdout)
    (folder / "cfg.toml").write_text(CONFIG)
    return folder


def tournament(workdir: Path, out: str, backend: str, address: str | None):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("RAY_ADDRESS", None)
    if address:
        env["RAY_ADDRESS"] = address
    return subprocess.Popen([sys.executable, "-m", "coop_sa.cli", "tournament", "cfg.toml",
                             "--backend", backend, "--workers", "2", "--out", out,
                             "--no-progress"], cwd=workdir, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def finish(proc: subprocess.Popen) -> str:
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err.decode()[-3000:]
    return out.decode()


def check_recordings(out: Path) -> None:
    """Every episode's MCAP record is under --out on the driver, exactly once."""
    episodes = read_logs([out / "recordings"])
    keys = [(json.dumps(e.header["meta"]["cell"], sort_keys=True),
             e.header["meta"]["arbiter_label"], e.header["seed"]) for e in episodes]
    assert len(keys) == len(set(keys)) == TOTAL


def stored(out: Path) -> list[dict]:
    lines = (out / "episodes.jsonl").read_text().splitlines()[1:] if out.exists() else []
    return [json.loads(line) for line in lines if line.strip()]


def test_cluster_matches_process_backend_and_survives_a_node(cluster, workdir):
    finish(tournament(workdir, "proc", "process", None))
    finish(tournament(workdir, "ray", "ray", cluster.address))
    reference = (workdir / "proc" / "summary.json").read_text()
    assert (workdir / "ray" / "summary.json").read_text() == reference
    records = stored(workdir / "ray")
    assert len(records) == TOTAL
    assert len({r["node"] for r in records}) == 2          # both nodes played
    check_recordings(workdir / "ray")

    raylet = cluster.raylet(1)
    run = tournament(workdir, "killed", "ray", cluster.address)
    deadline = time.monotonic() + 300
    store = workdir / "killed" / "episodes.jsonl"
    while not store.exists() or store.read_bytes().count(b"\n") < TOTAL // 4:
        assert run.poll() is None, run.communicate()[1].decode()[-3000:]
        assert time.monotonic() < deadline
        time.sleep(0.05)
    os.kill(raylet, signal.SIGKILL)
    finish(run)
    records = stored(workdir / "killed")
    assert len(records) == TOTAL        # a batch lost with the node is stored once
    nodes = [r["node"] for r in records]
    assert len(set(nodes[:TOTAL // 4])) == 2     # both nodes played before the kill,
    assert len(set(nodes[-TOTAL // 4:])) == 1    # one after it
    assert (workdir / "killed" / "summary.json").read_text() == reference
    check_recordings(workdir / "killed")
