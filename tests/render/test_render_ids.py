"""`render --ids`: node ids beside their nodes, thinned so that no two labels overlap; and `-o`
into a folder that does not exist is a usage error that creates nothing."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from navlang.cli import main
from navlang.render.picture import roadmap_scene
from navlang.render.scene import Anchor, Text, text_width
from navlang.roadmap.build import build_roadmap
from navlang.world.config import load_config
from navlang.world.load import load_world

OFFICE = Path(__file__).resolve().parents[2] / "programs" / "office"
DATASETS = Path(__file__).resolve().parents[3] / "shared" / "datasets"


def _box(scene, text: Text) -> tuple[float, float, float, float]:
    x, y = scene.view.to_px(text.at)
    x += text.offset[0]
    y += text.offset[1]
    width = text_width(text.text, text.size)
    if text.anchor is Anchor.MIDDLE:
        x -= width / 2
    elif text.anchor is Anchor.END:
        x -= width
    return (x, y - text.size * 0.8, x + width, y)


def _labels(world_toml: Path) -> tuple[list[Text], list[Text], int]:
    world = load_world(load_config(world_toml))
    roadmap = build_roadmap(world)
    scene = roadmap_scene(world, roadmap, title="t", ids=True)
    texts = [i for i in scene.items if isinstance(i, Text)]
    ids = [t for t in texts if t.role == "node-id"]
    names = [t for t in texts if t.role == "label"]
    boxes = [_box(scene, t) for t in ids + names]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not (a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]), (a, b)
    return ids, names, roadmap.node_count


def test_office_ids_label_every_node_and_keep_landmark_names() -> None:
    ids, names, count = _labels(OFFICE / "world.toml")
    assert sorted(int(t.text) for t in ids) == list(range(count))
    assert sorted(t.text for t in names) == ["corner", "door", "exit", "pillar", "sign"]


def test_a_dense_graph_is_thinned(tmp_path: Path) -> None:
    source = DATASETS / "posegraphs" / "intel.g2o"
    if not source.exists():
        pytest.skip("shared datasets not present")
    (tmp_path / "intel.g2o").write_bytes(source.read_bytes())
    (tmp_path / "world.toml").write_text('[world]\nposegraph = "intel.g2o"\n')
    ids, _, count = _labels(tmp_path / "world.toml")
    assert 100 < len(ids) < count


def test_ids_in_the_svg(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(OFFICE)
    out = tmp_path / "ids.svg"
    assert main(["render", "--roadmap-only", "--ids", "-o", str(out)]) == 0
    assert len(re.findall(r'class="node-id"', out.read_text())) == 45
    plain = tmp_path / "plain.svg"
    assert main(["render", "--roadmap-only", "-o", str(plain)]) == 0
    assert "node-id" not in plain.read_text()


@pytest.mark.parametrize(
    "argv",
    [
        ["render", "--roadmap-only", "-o"],
        ["render", "mcs1.nav", "-o"],
        ["graph", "mcs1.nav", "-o"],
        ["pano", "build", "--keyframe", "0", "-o"],
    ],
)
def test_output_into_a_missing_folder_is_a_usage_error(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    argv: list[str],
) -> None:
    monkeypatch.chdir(OFFICE)
    suffix = ".json" if argv[0] == "graph" else ".png"
    target = tmp_path / "no" / "such" / f"x{suffix}"
    try:
        code = main([*argv, str(target)])
    except SystemExit as exc:
        code = int(exc.code or 0)
    assert code == 2
    assert "does not exist" in capsys.readouterr().err
    assert not (tmp_path / "no").exists()
