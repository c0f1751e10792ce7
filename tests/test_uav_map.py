"""UAV map files: the default map, the format, and errors that name the line and column."""

from __future__ import annotations

import pytest

from coop_sa.cli import main
from games.uav.grid import MapError, load_map, parse_map, render_text


def test_default_map_has_four_waypoints_and_starts_at_w1():
    m = load_map("default")
    assert m.n_waypoints == 4
    assert m.start == m.waypoints[0]
    assert (m.rows, m.cols) == (4, 4)
    assert render_text(m) == "1.X2\n..X.\n....\n3X.4"
    # every waypoint reachable; shortest flights W1->W2->W3->W4 are 7, 6 and 5 moves
    hops = [m.distances_to(m.waypoints[i + 1])[m.waypoints[i]] for i in range(3)]
    assert hops == [7, 6, 5]


def test_start_symbol_and_comments():
    m = parse_map("; a comment\nS.1  ; trailing comment\nX.2\n")
    assert m.start == (0, 0) and m.waypoints == ((0, 2), (1, 2))
    assert m.cell_name((0, 0)) == "r0c0" and m.cell_name((1, 2)) == "W2"
    assert m.neighbours((0, 1)) == [(1, (0, 2)), (2, (1, 1)), (3, (0, 0))]


@pytest.mark.parametrize("text, where, words", [
    ("1..\n..2\n", "m:1:1", "no start"),
    ("start: W1\n1.X\nXX.\n..2\n", "m:4:3", "W2 is unreachable"),
    ("start: W1\n1.?\n..2\n", "m:2:3", "unknown symbol '?'"),
    ("start: W1\n1..\n.2\n", "m:3:3", "ragged rows"),
    ("start: W1\n1..\n...2\n", "m:3:4", "ragged rows"),
    ("start: W3\n1.2\n", "m:1:1", "W3 is not a waypoint"),
    ("start: W1\n1.3\n", "m:2:1", "missing W2"),
    ("start: W1\n1.1\n", "m:2:3", "W1 appears twice"),
    ("S.1\nS.2\n", "m:2:1", "a second start"),
    ("start: W1\n...\n", "m:2:1", "no waypoints"),
    ("start: north\n1.2\n", "m:1:1", "bad start directive"),
])
def test_bad_maps_name_line_and_column(text, where, words):
    with pytest.raises(MapError) as exc:
        parse_map(text, name="m")
    msg = str(exc.value)
    assert msg.startswith(where + ":"), msg
    assert words in msg


def test_missing_map_file_lists_shipped_maps(tmp_path):
    with pytest.raises(MapError, match="no such map file.*default"):
        load_map(tmp_path / "nope.txt")


def test_bad_map_at_the_cli_is_one_line_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.txt"
    bad.write_text("start: W1\n1.X\nXX.\n..2\n")
    code = main(["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto",
                 "--arbiter", "uav-always-auto", "--game-arg", f"map={bad}", "--games", "1",
                 "--no-progress"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1
    assert err[0].startswith("coop-sa: error: ") and f"{bad}:4:3" in err[0]
    assert "unreachable" in err[0]
