"""Keyframe images on disk: `keyframes/<keyframe>/<camera name>.png|.jpg` for a rig, or
`keyframes/<keyframe>.png|.jpg` when keyframes are panoramas. Reading never crashes: a
missing, corrupt or wrongly sized image is a diagnostic naming the file."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.world.files import display_name
from navlang.world.imagecodec import decode
from navlang.world.model import Rig

Image = npt.NDArray[np.uint8]
SUFFIXES = (".png", ".jpg", ".jpeg")
# OpenCV logs decoder complaints to stderr; a corrupt image is reported as a diagnostic instead.
cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)


def shown(path: Path) -> str:
    """A path as diagnostics show it (the world package's rule: as given, POSIX form)."""
    return display_name(path)


def find_image(stem: Path) -> Path | None:
    """The first of stem.png, stem.jpg, stem.jpeg that exists."""
    for suffix in SUFFIXES:
        candidate = stem.with_name(stem.name + suffix)
        if candidate.is_file():
            return candidate
    return None


def read_image(path: Path) -> Image:
    """A colour image (BGR, 8 bits); raises DiagnosticError when it cannot be decoded."""
    try:
        data = np.fromfile(path, dtype=np.uint8)
    except OSError as exc:
        raise DiagnosticError(
            [error("E603", f"cannot read image `{shown(path)}`: {exc.strerror}", file=shown(path))]
        ) from None
    image = decode(data, cv2.IMREAD_COLOR)
    if image is None:
        raise DiagnosticError(
            [error("E603", f"image `{shown(path)}` is corrupt or not an image", file=shown(path))]
        )
    return np.asarray(image, dtype=np.uint8)


def camera_images(folder: Path, rig: Rig, keyframe: int) -> list[Image]:
    """One image per rig camera, in rig order; every problem reported in one go."""
    problems: list[Diagnostic] = []
    images: list[Image] = []
    base = folder / str(keyframe)
    for camera in rig.cameras:
        path = find_image(base / camera.name)
        if path is None:
            expected = shown(base / f"{camera.name}.png")
            problems.append(
                error(
                    "E602",
                    f"keyframe {keyframe} has no image for camera `{camera.name}`",
                    file=expected,
                    notes=(f"expected `{expected}` (or `.jpg`)",),
                )
            )
            continue
        try:
            image = read_image(path)
        except DiagnosticError as exc:
            problems.extend(exc.diagnostics)
            continue
        height, width = image.shape[:2]
        if (width, height) != (camera.width, camera.height):
            problems.append(
                error(
                    "E604",
                    f"image `{shown(path)}` is {width}×{height} but the rig says camera "
                    f"`{camera.name}` is {camera.width}×{camera.height}",
                    file=shown(path),
                    notes=(f"camera `{camera.name}` is at {shown(rig.source)}:{camera.line}",),
                )
            )
            continue
        images.append(image)
    if problems:
        raise DiagnosticError(problems)
    return images


def panorama_image(folder: Path, keyframe: int) -> Image:
    """The equirectangular image of a keyframe in a `keyframes_are_panoramas` world."""
    path = find_image(folder / str(keyframe))
    if path is None:
        expected = shown(folder / f"{keyframe}.png")
        raise DiagnosticError(
            [
                error(
                    "E602",
                    f"keyframe {keyframe} has no panorama image",
                    file=expected,
                    notes=(f"expected `{expected}` (or `.jpg`)",),
                )
            ]
        )
    return read_image(path)


def encode(image: npt.NDArray[Any], path: Path) -> bytes:
    """Image bytes in the format the output file's suffix names (PNG unless .jpg/.jpeg)."""
    suffix = path.suffix.lower()
    ok, data = cv2.imencode(".jpg" if suffix in (".jpg", ".jpeg") else ".png", image)
    if not ok:  # pragma: no cover - OpenCV encodes any 8-bit image
        raise ValueError(f"cannot encode {path}")
    return bytes(data.tobytes())
