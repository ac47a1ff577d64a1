"""`landmark show` labels draw non-Latin names (Noto Sans CJK through cv2.FontFace), and say so
when they cannot (W620)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pano_rigs import ring, write_world

from navlang import cli
from navlang.pano import labels
from navlang.pano.show import highlight


def _label(text: str) -> np.ndarray:
    panorama = np.full((256, 512, 3), 128, dtype=np.uint8)
    mask = np.zeros((256, 512), dtype=bool)
    mask[120:160, 200:260] = True
    return highlight(panorama, mask, text)


def test_the_shipped_font_is_used() -> None:
    assert labels.label_font()[1], "noto-cjk-sans-jp-regular is a pinned dependency"


@pytest.mark.parametrize("name", ["ロボット", "机器人", "로봇", "склад"])
def test_non_latin_names_are_not_question_marks(name: str) -> None:
    drawn = _label(name)
    marks = _label("?" * len(name))
    assert not np.array_equal(drawn, marks)
    assert not np.array_equal(drawn, _label(""))


def test_a_label_is_deterministic() -> None:
    assert np.array_equal(_label("ロボット: the robot"), _label("ロボット: the robot"))


def test_without_the_font_a_warning_names_the_fix(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    write_world(tmp_path / "w", ring(4, fov=100))
    monkeypatch.chdir(tmp_path / "w")
    argv = ["landmark", "add", "ロボット", "--keyframe", "0", "--camera", "1", "--box", "4,4,40,30"]
    assert cli.main(argv) == 0
    fallback = (labels.label_font()[0], False)
    monkeypatch.setattr(labels, "label_font", lambda: fallback)
    code = cli.main(["landmark", "show", "ロボット", "--width", "256", "-o", "r.png"])
    err = capsys.readouterr().err
    assert code == 0 and (tmp_path / "w" / "r.png").exists()
    assert "warning[W620]" in err and "pip install noto-cjk-sans-jp-regular" in err
    assert cli.main(["landmark", "show", "door", "--width", "256", "-o", "d.png"]) == 0
    assert "W620" not in capsys.readouterr().err
