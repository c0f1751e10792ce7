"""The UAV surveillance map: a grid read from a plain text file.

Format (one character per cell, one grid row per line)::

    ; comment lines start with ';' (blank lines are ignored too)
    start: W1        ; optional directive: start on waypoint k (else put 'S' in the grid)
    1..X.
    .X..2

``.`` free cell, ``X`` no-fly cell, ``S`` start (a free cell), ``1``-``9`` waypoints W1..W9
(numbered 1..n with no gaps). Exactly one start: an ``S`` or a ``start: Wk`` line. Every
waypoint must be reachable from the start through free cells (moves N/E/S/W). A bad map raises
``MapError`` naming the file, line and column.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from coop_sa.errors import SpecError
from coop_sa.limits import MAX_MAP_BYTES, MAX_MAP_CELLS, read_user_text

FREE, NOFLY, START = ".", "X", "S"
MOVES: tuple[tuple[str, int, int], ...] = (("N", -1, 0), ("E", 0, 1), ("S", 1, 0), ("W", 0, -1))
MAPS_DIR = Path(__file__).with_name("maps")


class MapError(SpecError):
    """A UAV map file is malformed (the message names the line and column)."""


@dataclass(frozen=True)
class UAVMap:
    """A parsed map: free cells, waypoints W1..Wn (in order) and the start cell."""

    rows: int
    cols: int
    free: frozenset[tuple[int, int]]
    waypoints: tuple[tuple[int, int], ...]
    start: tuple[int, int]
    name: str = "map"
    text: str = field(default="", compare=False, repr=False)

    @property
    def n_waypoints(self) -> int:
        return len(self.waypoints)

    def cells(self) -> list[tuple[int, int]]:
        """Free cells in row-major order (the order of the model's cell index)."""
        return sorted(self.free)

    @cached_property
    def _waypoint_index(self) -> dict[tuple[int, int], int]:
        return {cell: i for i, cell in enumerate(self.waypoints)}

    @cached_property
    def _neighbours(self) -> dict[tuple[int, int], list[tuple[int, tuple[int, int]]]]:
        table = {}
        for cell in self.free:
            table[cell] = [(m, (cell[0] + dr, cell[1] + dc))
                           for m, (_, dr, dc) in enumerate(MOVES)
                           if (cell[0] + dr, cell[1] + dc) in self.free]
        return table

    def waypoint_at(self, cell: tuple[int, int]) -> int | None:
        """Index (0-based) of the waypoint at ``cell``, or None."""
        return self._waypoint_index.get(cell)

    def cell_name(self, cell: tuple[int, int]) -> str:
        w = self._waypoint_index.get(cell)
        return f"W{w + 1}" if w is not None else f"r{cell[0]}c{cell[1]}"

    def neighbours(self, cell: tuple[int, int]) -> list[tuple[int, tuple[int, int]]]:
        """(move index, next cell) for every legal move from ``cell`` (a free cell)."""
        return self._neighbours.get(cell, [])

    def distances_to(self, target: tuple[int, int]) -> dict[tuple[int, int], int]:
        """BFS distance (in moves) from every free cell to ``target``."""
        dist = {target: 0}
        queue = deque([target])
        while queue:
            cell = queue.popleft()
            for _, nxt in self.neighbours(cell):
                if nxt not in dist:
                    dist[nxt] = dist[cell] + 1
                    queue.append(nxt)
        return dist


_Placed = tuple[int, int, tuple[int, int]]   # (line, column, cell) of a symbol in the file


def _grid_lines(text: str, name: str
                ) -> tuple[list[tuple[int, str]], tuple[int, int, int] | None]:
    """The grid rows as (line number, row text), comments and blank lines dropped, and the
    ``start: Wk`` directive as (line, column, k) if there is one."""
    grid: list[tuple[int, str]] = []
    start_directive: tuple[int, int, int] | None = None
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split(";", 1)[0].rstrip()
        if not line.strip():
            continue
        stripped = line.lstrip()
        if stripped.lower().startswith("start:"):
            col = len(line) - len(stripped) + 1
            value = stripped[len("start:"):].strip()
            if not (len(value) >= 2 and value[0] in "Ww" and value[1:].isdigit()):
                raise MapError(f"{name}:{lineno}:{col}: bad start directive {stripped!r}; "
                               "write 'start: W1'")
            if start_directive is not None:
                raise MapError(f"{name}:{lineno}:{col}: a second start directive")
            start_directive = (lineno, col, int(value[1:]))
            continue
        grid.append((lineno, line))
    return grid, start_directive


def _read_cells(grid: list[tuple[int, str]], width: int, name: str
                ) -> tuple[set[tuple[int, int]], dict[int, _Placed], _Placed | None]:
    """The free cells, the waypoints (number -> where) and the 'S' start (if any), with
    every symbol checked."""
    free: set[tuple[int, int]] = set()
    waypoints: dict[int, _Placed] = {}
    start: _Placed | None = None
    for r, (lineno, row) in enumerate(grid):
        if len(row) != width:
            col = min(len(row), width) + 1
            raise MapError(f"{name}:{lineno}:{col}: ragged rows: this row has {len(row)} cells, "
                           f"the first row (line {grid[0][0]}) has {width}")
        for c, ch in enumerate(row):
            where = f"{name}:{lineno}:{c + 1}"
            if ch == NOFLY:
                continue
            if ch == FREE:
                free.add((r, c))
            elif ch == START:
                if start is not None:
                    raise MapError(f"{where}: a second start 'S' (the first is at line "
                                   f"{start[0]}, column {start[1]})")
                start = (lineno, c + 1, (r, c))
                free.add((r, c))
            elif ch.isdigit() and ch != "0":
                k = int(ch)
                if k in waypoints:
                    raise MapError(f"{where}: waypoint W{k} appears twice (also at line "
                                   f"{waypoints[k][0]}, column {waypoints[k][1]})")
                waypoints[k] = (lineno, c + 1, (r, c))
                free.add((r, c))
            else:
                raise MapError(f"{where}: unknown symbol {ch!r}; use '.' free, 'X' no-fly, "
                               "'S' start, '1'-'9' waypoints")
    return free, waypoints, start


def _the_start(start: _Placed | None, start_directive: tuple[int, int, int] | None,
               waypoints: dict[int, _Placed], first_line: int, name: str) -> _Placed:
    """Exactly one start: the grid's 'S' or the directive's waypoint."""
    if start_directive is not None:
        lineno, col, k = start_directive
        if start is not None:
            raise MapError(f"{name}:{lineno}:{col}: two starts: this directive and the 'S' at "
                           f"line {start[0]}, column {start[1]}")
        if k not in waypoints:
            raise MapError(f"{name}:{lineno}:{col}: start W{k} is not a waypoint of the map")
        start = (lineno, col, waypoints[k][2])
    if start is None:
        raise MapError(f"{name}:{first_line}:1: no start: put 'S' in the grid or a "
                       "'start: W1' line")
    return start


def parse_map(text: str, name: str = "map") -> UAVMap:
    """Parse the text of a map file; ``name`` (usually the path) prefixes every error."""
    grid, start_directive = _grid_lines(text, name)
    if not grid:
        raise MapError(f"{name}:1:1: the map has no grid rows")
    width = len(grid[0][1])
    if len(grid) * width > MAX_MAP_CELLS:
        raise MapError(f"{name}:1:1: {len(grid)} rows x {width} columns = {len(grid) * width} "
                       f"cells; a map may have at most {MAX_MAP_CELLS}")
    free, waypoints, start = _read_cells(grid, width, name)
    if not waypoints:
        raise MapError(f"{name}:{grid[0][0]}:1: the map has no waypoints ('1'-'9')")
    missing = [k for k in range(1, max(waypoints) + 1) if k not in waypoints]
    if missing:
        raise MapError(f"{name}:{grid[0][0]}:1: waypoints must be numbered 1..n without gaps; "
                       f"missing W{missing[0]}")
    start_line, start_col, start_cell = _the_start(start, start_directive, waypoints,
                                                   grid[0][0], name)
    the_map = UAVMap(rows=len(grid), cols=width, free=frozenset(free),
                     waypoints=tuple(waypoints[k][2] for k in sorted(waypoints)),
                     start=start_cell, name=name, text=text)
    reach = the_map.distances_to(start_cell)
    for k in sorted(waypoints):
        lineno, col, cell = waypoints[k]
        if cell not in reach:
            raise MapError(f"{name}:{lineno}:{col}: waypoint W{k} is unreachable from the start "
                           f"(line {start_line}, column {start_col})")
    return the_map


def load_map(map_ref: str | Path | UAVMap = "default") -> UAVMap:
    """A map by shipped name (``default`` = games/uav/maps/default.txt) or by file path."""
    if isinstance(map_ref, UAVMap):
        return map_ref
    ref = str(map_ref)
    path = Path(ref)
    if not path.suffix and (MAPS_DIR / f"{ref}.txt").is_file():
        path = MAPS_DIR / f"{ref}.txt"
    if not path.is_file():
        shipped = ", ".join(sorted(p.stem for p in MAPS_DIR.glob("*.txt")))
        raise MapError(f"{ref}: no such map file (shipped maps: {shipped})")
    text = read_user_text(path, "map", MAX_MAP_BYTES, MapError)
    return parse_map(text, name=str(path) if path.parent != MAPS_DIR else path.stem)


def render_text(the_map: UAVMap) -> str:
    """The map's grid as text (without the start directive)."""
    out = []
    for r in range(the_map.rows):
        row = []
        for c in range(the_map.cols):
            cell = (r, c)
            w = the_map.waypoint_at(cell)
            row.append(str(w + 1) if w is not None else FREE if cell in the_map.free else NOFLY)
        out.append("".join(row))
    return "\n".join(out)
