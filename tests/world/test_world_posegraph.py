"""Pose-graph readers: g2o, TUM, KITTI, navlang JSON, format detection, every error case."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from navlang.diagnostics import DiagnosticError
from navlang.world.posegraph import read_posegraph

INFO2 = "1 0 0 1 0 1"
INFO3 = " ".join(
    [
        "1",
        "0",
        "0",
        "0",
        "0",
        "0",
        "1",
        "0",
        "0",
        "0",
        "0",
        "1",
        "0",
        "0",
        "0",
        "1",
        "0",
        "0",
        "1",
        "0",
        "1",
    ]
)


def graph(tmp_path: Path, text: str, name: str = "g.g2o", fmt: str = "auto"):
    path = tmp_path / name
    path.write_text(text)
    return read_posegraph(path, fmt)


def problems(tmp_path: Path, text: str, name: str = "g.g2o", fmt: str = "auto"):
    with pytest.raises(DiagnosticError) as caught:
        graph(tmp_path, text, name, fmt)
    return [
        (d.code, d.primary.span.line if d.primary else None, d.message)
        for d in caught.value.diagnostics
    ]


# --- g2o ---


def test_g2o_se2_and_se3_positions_in_file_order(tmp_path: Path) -> None:
    g = graph(
        tmp_path,
        "# header\n\nVERTEX_SE2 5 1.5 -2 0.3\n"
        "VERTEX_SE3:QUAT 2 1 2 3 0 0 0 1\n"
        f"EDGE_SE2 5 2 1 0 0 {INFO2}\n"
        f"EDGE_SE3:QUAT 2 5 1 0 0 0 0 0 1 {INFO3}  # trailing comment\n",
    )
    assert g.format == "g2o"
    assert g.ids.tolist() == [5, 2]
    assert g.positions.tolist() == [[1.5, -2.0, 0.0], [1.0, 2.0, 3.0]]
    assert g.edges.tolist() == [[5, 2], [2, 5]]
    assert g.ids.dtype == np.int64 and g.positions.dtype == np.float64
    assert g.warnings == () and g.skipped == {}


def test_odd_whitespace_lines_read_the_same(tmp_path: Path) -> None:
    plain = graph(tmp_path, f"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 2 0\nEDGE_SE2 0 1 1 0 0 {INFO2}\n")
    odd = graph(
        tmp_path,
        f"VERTEX_SE2 0 0 0 0\r\n  VERTEX_SE2\t1  1 2 0\r\nEDGE_SE2 0 1 1 0 0 {INFO2}\r\n",
    )
    assert odd.ids.tolist() == plain.ids.tolist()
    assert odd.positions.tolist() == plain.positions.tolist()
    assert odd.edges.tolist() == plain.edges.tolist()


def test_skipped_tags_are_counted(tmp_path: Path) -> None:
    g = graph(tmp_path, "VERTEX_SE2 0 0 0 0\nFIX 0\nVERTEX_XY 7 1 2\nFIX 1\n")
    assert g.skipped == {"FIX": 2, "VERTEX_XY": 1}
    [w] = g.warnings
    assert (w.code, w.primary.span.line) == ("W311", 2)
    assert w.message == "skipped 3 lines with tags navlang does not read"


def test_indefinite_information_is_a_warning_with_a_count(tmp_path: Path) -> None:
    g = graph(
        tmp_path,
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
        f"EDGE_SE2 0 1 1 0 0 {INFO2}\n"
        "EDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n"
        "EDGE_SE2 1 0 1 0 0 1 2 0 1 0 1\n",
    )
    assert g.indefinite_information == 2
    [w] = g.warnings
    assert (w.code, w.primary.span.line) == ("W310", 4)
    assert w.message.startswith("2 of 3 edges have an information matrix")


def test_se3_information_checked(tmp_path: Path) -> None:
    bad = INFO3.split()
    bad[1] = "5"  # I(x, y) = 5 with unit diagonal: indefinite
    g = graph(
        tmp_path,
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        f"EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 {INFO3}\n"
        f"EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 {' '.join(bad)}\n",
    )
    assert g.indefinite_information == 1


@pytest.mark.parametrize(
    ("line", "code", "message"),
    [
        ("VERTEX_SE2 1 2 3", "E311", "VERTEX_SE2 on line 2 has 4 values, expected 5"),
        ("VERTEX_SE2 1 2 3 4 5", "E311", "VERTEX_SE2 on line 2 has 6 values, expected 5"),
        (f"EDGE_SE2 0 0 1 0 0 {INFO2} 9", "E311", "EDGE_SE2 on line 2 has 13 values, expected 12"),
        ("VERTEX_SE2 1 nan 0 0", "E312", "VERTEX_SE2 on line 2 has a value that is not finite"),
        ("VERTEX_SE2 1 0 -inf 0", "E312", "VERTEX_SE2 on line 2 has a value that is not finite"),
        ("VERTEX_SE2 1 0 abc 0", "E312", "VERTEX_SE2 on line 2 has `abc` where a number belongs"),
        ("VERTEX_SE2 1.5 0 0 0", "E312", "vertex on line 2 has an id that is not a whole number"),
        ("VERTEX_SE2 0 5 5 0", "E313", "duplicate vertex id `0`"),
        (
            f"EDGE_SE2 0 7 1 0 0 {INFO2}",
            "E314",
            "edge on line 2 refers to vertex `7`, which is not in the pose graph",
        ),
        (
            "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 2",
            "E315",
            "vertex on line 2 has a quaternion of length 2, not 1",
        ),
        (
            f"EDGE_SE3:QUAT 0 0 1 0 0 0 0.5 0 1 {INFO3}",
            "E315",
            "edge on line 2 has a quaternion of length 1.11803, not 1",
        ),
    ],
)
def test_g2o_errors_name_the_line(tmp_path: Path, line: str, code: str, message: str) -> None:
    assert problems(tmp_path, f"VERTEX_SE2 0 0 0 0\n{line}\n") == [(code, 2, message)]


def test_duplicate_names_both_lines(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError) as caught:
        graph(tmp_path, "VERTEX_SE2 3 0 0 0\nVERTEX_SE2 1 0 0 0\nVERTEX_SE2 3 1 1 0\n")
    [d] = caught.value.diagnostics
    assert d.primary.span.line == 3 and d.secondary[0].span.line == 1
    assert (d.primary.span.column, d.primary.span.end_column) == (12, 13)


@pytest.mark.parametrize(
    ("bad_id", "words"),
    [
        ("nan", "an id that is not a whole number"),
        ("-inf", "an id that is not a whole number"),
        ("1e300", "an id beyond ±2^53, the largest navlang reads exactly"),
        ("9223372036854775808", "an id beyond ±2^53, the largest navlang reads exactly"),
        ("-9223372036854775808", "an id beyond ±2^53, the largest navlang reads exactly"),
    ],
)
def test_non_finite_or_huge_ids_are_errors_without_numpy_warnings(
    tmp_path: Path, bad_id: str, words: str
) -> None:
    # numpy's "invalid value encountered in cast" on stderr broke `--error-format json`.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found = problems(tmp_path, f"VERTEX_SE2 {bad_id} 0 0 0\nVERTEX_SE2 1 1 0 0\n")
    assert ("E312", 1, f"vertex on line 1 has {words}") in found


def test_every_bad_line_reported(tmp_path: Path) -> None:
    found = problems(tmp_path, "VERTEX_SE2 0 0 0\nVERTEX_SE2 1 0 0 0\nVERTEX_SE2 2 x 0 0\n")
    assert [(c, line) for c, line, _ in found] == [("E311", 1), ("E312", 3)]


def test_empty_g2o(tmp_path: Path) -> None:
    assert problems(tmp_path, "# nothing\n\n") == [
        ("E316", None, "pose graph has no vertex or edge lines")
    ]
    assert problems(tmp_path, "") == [("E316", None, "pose graph has no vertex or edge lines")]
    [(code, _, _)] = problems(tmp_path, "FIX 1\n")
    assert code == "E316"


def test_edges_only_chained_along_a_bfs_tree(tmp_path: Path) -> None:
    half = math.pi / 2
    g = graph(
        tmp_path,
        f"EDGE_SE2 10 11 1 0 {half} {INFO2}\n"
        f"EDGE_SE2 12 11 -1 0 0 {INFO2}\n"  # reversed: 12 -> 11 is 1 m back, so 12 = 11 (+) 1 m
        f"EDGE_SE2 11 12 5 5 0 {INFO2}\n",  # same pair, later line: not on the tree
    )
    assert g.ids.tolist() == [10, 11, 12]
    assert np.allclose(g.positions, [[0, 0, 0], [1, 0, 0], [1, 1, 0]])
    assert g.warnings == ()


def test_edges_only_se3_and_parts(tmp_path: Path) -> None:
    s = math.sqrt(0.5)
    g = graph(
        tmp_path,
        f"EDGE_SE3:QUAT 0 1 1 0 0 0 0 {s} {s} {INFO3}\n"
        f"EDGE_SE3:QUAT 1 2 1 0 0 0 0 0 1 {INFO3}\n"
        f"EDGE_SE3:QUAT 7 8 0 0 2 0 0 0 1 {INFO3}\n",
    )
    assert np.allclose(g.positions, [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 0], [0, 0, 2]])
    [w] = g.warnings
    assert w.code == "W312" and "2 unconnected parts" in w.message


# --- TUM and KITTI ---


def test_tum(tmp_path: Path) -> None:
    g = graph(
        tmp_path,
        "# timestamp tx ty tz qx qy qz qw\n1.0 1 2 3 0 0 0 1\n\n2.0 4 5 6 0 0 0.6 0.8\n",
        "t.txt",
    )
    assert g.format == "tum" and g.ids.tolist() == [0, 1]
    assert g.positions.tolist() == [[1, 2, 3], [4, 5, 6]]
    assert g.edges.tolist() == [[0, 1]]


def test_tum_errors(tmp_path: Path) -> None:
    text = "1.0 1 2 3 0 0 0 1\n2.0 4 5 6 0 0 1\n3.0 4 5 6 0 0 0 3\n"
    assert problems(tmp_path, text, "t.txt", "tum") == [
        ("E311", 2, "TUM pose on line 2 has 7 values, expected 8"),
    ]
    text = "1.0 1 2 3 0 0 0 1\n4 inf 0 0 0 0 0 1\n"
    assert problems(tmp_path, text, "t.txt", "tum") == [
        ("E312", 2, "TUM pose on line 2 has a value that is not finite"),
    ]
    text = "1.0 1 2 3 0 0 0 1\n3.0 4 5 6 0 0 0 3\n"
    assert problems(tmp_path, text, "t.txt", "tum") == [
        ("E315", 2, "TUM pose on line 2 has a quaternion of length 3, not 1"),
    ]
    assert problems(tmp_path, "# only\n", "t.txt", "tum") == [
        ("E316", None, "trajectory file has no poses")
    ]


def test_kitti(tmp_path: Path) -> None:
    g = graph(tmp_path, "1 0 0 5 0 1 0 6 0 0 1 7\n0 -1 0 1 1 0 0 2 0 0 1 3\n", "k.txt")
    assert g.format == "kitti" and g.positions.tolist() == [[5, 6, 7], [1, 2, 3]]
    assert problems(tmp_path, "1 0 0 5 0 1 0 6 0 0 2 7\n", "k.txt") == [
        (
            "E315",
            1,
            "KITTI pose on line 1 has a rotation that is not orthonormal with determinant 1",
        )
    ]
    assert problems(
        tmp_path, "1 0 0 5 0 1 0 6 0 0 1 7\n1 0 0 5 0 1 0 6 0 0 1\n", "k.txt", "kitti"
    ) == [("E311", 2, "KITTI pose on line 2 has 11 values, expected 12")]


# --- navlang JSON ---


def test_navlang_json_position_is_minus_rt_t(tmp_path: Path) -> None:
    rz = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # world-to-camera rotation
    data = {
        "keyposes": [
            {"id": 3, "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [1, 2, 3]},
            {"id": 4, "R": rz, "t": [1, 0, 0], "image": "kf4.png"},
        ],
        "edges": [[3, 4]],
    }
    g = graph(tmp_path, json.dumps(data), "p.json")
    assert g.format == "navlang-json" and g.ids.tolist() == [3, 4]
    # -R^T t: R^T = [[0,1,0],[-1,0,0],[0,0,1]], R^T (1,0,0) = (0,-1,0)
    assert np.allclose(g.positions, [[-1, -2, -3], [0, 1, 0]])
    assert g.edges.tolist() == [[3, 4]]


def test_navlang_json_errors_have_lines(tmp_path: Path) -> None:
    eye = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"
    text = (
        '{"keyposes": [\n'
        f'  {{"id": 0, "R": {eye}, "t": [0, 0, 0]}},\n'
        '  {"id": 1, "t": [0, 0, 0]}\n'
        "]}\n"
    )
    assert problems(tmp_path, text, "p.json") == [
        ("E317", 3, "`R` of keypose `1` must be a 3x3 list of numbers"),
    ]
    text = (
        '{"keyposes": [\n'
        f'  {{"id": 0, "R": {eye}, "t": [0, 0, 0]}},\n'
        f'  {{"id": 0, "R": {eye}, "t": [1, 0, 0]}}\n'
        '],\n"edges": [[0, 1],\n  [0, 9]]}\n'
    )
    with pytest.raises(DiagnosticError) as caught:
        graph(tmp_path, text, "p.json")
    found = [(d.code, d.primary.span.line, d.message) for d in caught.value.diagnostics]
    assert found == [
        ("E313", 3, "duplicate keypose id `0`"),
        ("E314", 5, "edge 0 refers to keypose `1`, which is not in the pose graph"),
        ("E314", 6, "edge 1 refers to keypose `9`, which is not in the pose graph"),
    ]
    assert caught.value.diagnostics[0].secondary[0].span.line == 2
    bad_r = {"id": 0, "R": [[2, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [0, 0, 0]}
    assert problems(tmp_path, json.dumps({"keyposes": [bad_r]}), "p.json") == [
        ("E315", 1, "keypose `0` has an `R` that is not a rotation")
    ]
    assert problems(tmp_path, '{"keyposes": [\n  {"id": 0,}\n]}', "p.json") == [
        (
            "E317",
            2,
            "pose graph is not valid JSON: expecting property name enclosed in double quotes",
        )
    ]
    assert problems(tmp_path, '{"keyposes": []}', "p.json") == [
        ("E316", 1, "pose graph has no keyposes")
    ]
    assert problems(tmp_path, '{"keypose": []}', "p.json") == [
        ("E317", 1, "unknown key `keypose` in the pose graph JSON"),
        ("E317", 1, "pose graph JSON has no `keyposes`"),
    ]


def test_navlang_json_errors_point_at_the_key_or_value(tmp_path: Path) -> None:
    def where(text: str) -> list[tuple[str, int, int, int, str]]:
        with pytest.raises(DiagnosticError) as caught:
            graph(tmp_path, text, "p.json")
        out = []
        for d in caught.value.diagnostics:
            span = d.primary.span if d.primary else None
            assert span is not None, d
            out.append(
                (
                    d.code,
                    span.line,
                    span.column,
                    span.end_column,
                    text.splitlines()[span.line - 1][span.column - 1 : span.end_column - 1],
                )
            )
        return out

    assert where('{"keyposes": [], "edge": []}') == [
        ("E317", 1, 18, 24, '"edge"'),
        ("E316", 1, 14, 15, "["),
    ]
    eye = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"
    text = (
        '{"keyposes": [\n'
        f'  {{"id": 0, "R": {eye}, "t": 5}},\n'
        f'  {{"id": 1.5, "R": {eye}, "t": [0, 0, 0]}},\n'
        '  "loose"\n'
        "]}\n"
    )
    assert where(text) == [
        ("E317", 2, 58, 59, "5"),
        ("E317", 3, 10, 13, "1.5"),
        ("E317", 4, 3, 10, '"loose"'),
    ]
    text = (
        '{"keyposes": [\n'
        f'  {{"id": 0, "R": {eye}, "t": [0, 0, 0]}},\n'
        f'  {{"t": [0, 0, 0], "R": {eye}, "id": 0}}\n'
        '], "edges": [[0, 3], 4]}\n'
    )
    assert where(text) == [
        ("E313", 3, 66, 67, "0"),
        ("E314", 4, 18, 19, "3"),
        ("E317", 4, 22, 23, "4"),
    ]


# --- detection ---


def test_auto_detection(tmp_path: Path) -> None:
    assert graph(tmp_path, "VERTEX_SE2 0 0 0 0\n", "graph.txt").format == "g2o"
    assert (
        graph(
            tmp_path,
            '{"keyposes": [{"id": 0, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0,0]}]}',
            "p.dat",
        ).format
        == "navlang-json"
    )
    assert problems(tmp_path, "# c\n1 2 3 4 5\n", "p.txt") == [
        (
            "E310",
            None,
            "cannot tell the pose graph format of `" + (tmp_path / "p.txt").as_posix() + "`",
        )
    ]
    assert problems(tmp_path, "", "p.txt")[0][0] == "E316"


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DiagnosticError) as caught:
        read_posegraph(tmp_path / "nope.g2o")
    assert caught.value.diagnostics[0].code == "E300"
