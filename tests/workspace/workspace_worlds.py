"""A small world written into a test's folder: a ladder-shaped pose graph (two rows of nodes
1 m apart, joined at every column) and landmarks with ASCII, CJK and emoji names."""

from __future__ import annotations

from pathlib import Path

from navlang.workspace.engine import Workspace

COLUMNS = 12
LANDMARKS = {"dock": 0, "café": 5, "倉庫": 11, "🚀 pad": 23, "gate": 17}


def node(row: int, column: int) -> int:
    return row * COLUMNS + column


def posegraph() -> str:
    lines = []
    for row in range(2):
        for column in range(COLUMNS):
            lines.append(f"VERTEX_SE2 {node(row, column)} {column} {row} 0")
    for row in range(2):
        for column in range(COLUMNS - 1):
            lines.append(f"EDGE_SE2 {node(row, column)} {node(row, column + 1)} 1 0 0 1 0 0 1 0 1")
    for column in range(COLUMNS):
        lines.append(f"EDGE_SE2 {node(0, column)} {node(1, column)} 0 1 0 1 0 0 1 0 1")
    return "\n".join(lines) + "\n"


def landmark_yaml(landmarks: dict[str, int]) -> str:
    lines = ["# landmarks of the test world", "landmarks:"]
    for name, vertex in landmarks.items():
        key = name if name.isidentifier() or name.isalpha() else f'"{name}"'
        lines += [f"  {key}:  # {name}", f"    node: {vertex}"]
    return "\n".join(lines) + "\n"


def write_world(folder: Path, landmarks: dict[str, int] | None = None) -> Path:
    """The world's `world.toml` in `folder` (created)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "world.toml").write_text(
        '[world]\nposegraph = "poses.g2o"\nlandmarks = "landmarks.yaml"\n\n'
        "[roadmap]\nk = 3\nradius = 1.1\ncollision_check = false\n\n"
        '[actions.photo]\nduration = 3\ndescription = "take a photo"\n\n'
        '[actions."open door"]\nduration = 1.5\n',
        encoding="utf-8",
    )
    (folder / "poses.g2o").write_text(posegraph(), encoding="utf-8")
    (folder / "landmarks.yaml").write_text(
        landmark_yaml(LANDMARKS if landmarks is None else landmarks), encoding="utf-8"
    )
    return folder / "world.toml"


def opened(folder: Path, text: str, version: int = 1) -> tuple[Workspace, Path]:
    """A world in `folder`, and an engine with the program `a.nav` of it open."""
    write_world(folder)
    workspace = Workspace()
    program = folder / "a.nav"
    workspace.open(program, text, version)
    return workspace, program
