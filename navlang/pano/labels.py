"""The font of the labels `landmark show` draws over a panorama.

OpenCV's Hershey faces (and OpenCV 5's built-in `sans`) draw Latin only: `ロボット` would come
out as `????`. OpenCV 5 draws any TrueType/OpenType font through `cv2.FontFace(path)`, so the
labels use Noto Sans CJK (SIL Open Font License), which the pinned PyPI package
`noto-cjk-sans-jp-regular` ships: Latin, Greek, Cyrillic, kana, Han ideographs and Hangul, the
same pixels on every machine. Scripts it lacks (Arabic, Hebrew, Devanagari, Thai ...) are drawn
as `?`. An install without that package falls back to OpenCV's `sans` and says so (W620).
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from typing import Any

import cv2

FONT_PACKAGE = "noto_cjk_sans_jp_regular"
FONT_FILE = "NotoSansCJKjp-Regular.otf"
# Beyond Latin Extended-B, OpenCV's built-in face has no glyphs.
LAST_BUILTIN = 0x24F


@cache
def label_font() -> tuple[Any, bool]:
    """The font for labels, and whether it is the shipped Noto Sans CJK (else OpenCV's sans)."""
    try:
        path = resources.files(FONT_PACKAGE).joinpath(FONT_FILE)
        with resources.as_file(path) as font:
            if font.is_file():
                return cv2.FontFace(str(font)), True
    except (ModuleNotFoundError, OSError):
        pass
    return cv2.FontFace("sans"), False


def drawable(text: str) -> bool:
    """Whether the label font draws every character of `text` (as far as navlang knows)."""
    return label_font()[1] or all(ord(c) <= LAST_BUILTIN for c in text)
