"""The house's layers, by rule: imports run one way and there are no import circles.

``coop_sa`` (the kernel) < ``planners`` < ``games`` < ``operators``: a module may import its
own package and the packages below it, never one above. Inside the kernel the sub-packages
are layered too (the paper's formalism imports nothing else of the project), and planners
never import the recorder, the window, tournaments or the CLI. Every import counts, at module
level or inside a function, ``TYPE_CHECKING`` ones included: an import hidden in a function
is still a dependency. The kernel reaches planners, games and operators only through
``coop_sa.play.registry`` (entry points and ``package.module:Name`` strings).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("coop_sa", "planners", "games", "operators")

# Inside the kernel, lowest first: a sub-package may import its own and those before it.
KERNEL = ("coop_sa.errors", "coop_sa.limits", "coop_sa.stats", "coop_sa.formalism",
          "coop_sa.play",
          "coop_sa.recording", "coop_sa.estimation", "coop_sa.view", "coop_sa.tournament",
          "coop_sa.cli", "coop_sa.__main__")
# What planners may not use of the kernel: the recorder, the window, tournaments, the CLI.
PLANNERS_MAY_NOT = ("coop_sa.recording", "coop_sa.view", "coop_sa.tournament", "coop_sa.cli")

# Imports that break a rule on purpose, each with its reason: (importer, imported) -> why.
EXCEPTIONS: dict[tuple[str, str], str] = {}


def modules() -> dict[str, Path]:
    found = {}
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            found[name.removesuffix(".__init__")] = path
    return found


MODULES = modules()


def _known(target: str) -> str | None:
    """The longest project module that ``target`` (a dotted name) names or lies in."""
    parts = target.split(".")
    while parts and ".".join(parts) not in MODULES:
        parts.pop()
    return ".".join(parts) or None


def imports_of(name: str, path: Path) -> set[str]:
    """Every project module that ``name`` imports, at any depth of its code."""
    out = set()
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([base] if base else []))
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for target in targets:
            found = _known(target)
            if found and found != name:
                out.add(found)
    return out


GRAPH = {name: imports_of(name, path) for name, path in MODULES.items()}
EDGES = sorted((a, b) for a, targets in GRAPH.items() for b in targets)


def _kernel_rank(module: str) -> int | None:
    for i, prefix in enumerate(KERNEL):
        if module == prefix or module.startswith(prefix + "."):
            return i
    return None


def broken_rules(a: str, b: str) -> list[str]:
    rank = {p: i for i, p in enumerate(PACKAGES)}
    pa, pb = a.split(".")[0], b.split(".")[0]
    why = []
    if rank[pb] > rank[pa]:
        why.append(f"{pa} is below {pb}")
    if pa == pb == "coop_sa":
        ra, rb = _kernel_rank(a), _kernel_rank(b)
        if ra is not None and rb is not None and rb > ra:
            why.append(f"{KERNEL[ra]} is below {KERNEL[rb]} in the kernel")
    if pa == "planners" and b.startswith(PLANNERS_MAY_NOT):
        why.append("planners never import the recorder, the window, tournaments or the CLI")
    return why


def test_the_import_graph_was_read():
    # the rules below are only as good as the graph: it must hold the edges we know of
    assert ("coop_sa.formalism.sa_system", "coop_sa.formalism.momdp") in EDGES
    assert ("planners.pomcp", "planners._pomcp_tabular") in EDGES
    assert ("operators.uav", "games.uav.world") in EDGES
    assert ("coop_sa.estimation.estimate", "coop_sa.estimation.latent") in EDGES
    assert all(_kernel_rank(m) is not None for m in MODULES
               if m.startswith("coop_sa.") and m.count(".") >= 1)


def test_every_rule_can_fail():
    assert broken_rules("coop_sa.play.models", "games.uav.model")
    assert broken_rules("planners.belief_arbiter", "coop_sa.recording.recorder")
    assert broken_rules("games.uav.env", "operators.uav")
    assert broken_rules("coop_sa.formalism.belief", "coop_sa.play.agents")
    assert not broken_rules("operators.uav", "games.uav.world")


def test_imports_run_one_way():
    broken = {(a, b): broken_rules(a, b) for a, b in EDGES}
    broken = {k: v for k, v in broken.items() if v and k not in EXCEPTIONS}
    assert not broken, "\n".join(f"{a} imports {b}: {'; '.join(v)}"
                                 for (a, b), v in sorted(broken.items()))


def test_every_exception_is_still_needed():
    assert not [k for k in EXCEPTIONS if k not in EDGES]


def _circles() -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    return found


def test_no_import_circles():
    assert _circles() == []


@pytest.mark.parametrize("package", ["games", "planners", "operators"])
def test_the_kernel_names_upper_layers_only_in_registry_strings(package):
    """No ``import``/``from`` of an upper layer anywhere in the kernel's code (the registry's
    entry points live in pyproject.toml)."""
    for name in MODULES:
        if name.startswith("coop_sa"):
            assert not [b for b in GRAPH[name] if b.split(".")[0] == package], name
