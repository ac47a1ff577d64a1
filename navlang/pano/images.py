"""Keyframe images on disk: `keyframes/<keyframe>/<camera name>.png|.jpg` for a rig, or
`keyframes/<keyframe>.png|.jpg` when keyframes are panoramas. Reading never crashes: a
missing, corrupt or wrongly sized image is a diagnostic naming the file."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.world.files import IMAGE_LIMIT, display_name, read_bytes
from navlang.world.imagecodec import decode
from navlang.world.imagesize import declared_size
from navlang.world.model import Camera, Rig
from navlang.world.occupancy import HEADER_BYTES, MAX_SIDE

Image = npt.NDArray[np.uint8]
SUFFIXES = (".png", ".jpg", ".jpeg")
# OpenCV logs decoder complaints to stderr; a corrupt image is reported as a diagnostic instead.
cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)


def shown(path: Path) -> str:
    """A path as diagnostics show it (the world package's rule: as given, POSIX form)."""
    return display_name(path)


def find_image(stem: Path) -> Path | None:
    """The first of stem.png, stem.jpg, stem.jpeg that exists (as anything: reading it says
    what is wrong with a folder or FIFO of that name)."""
    for suffix in SUFFIXES:
        candidate = stem.with_name(stem.name + suffix)
        if os.path.lexists(candidate):
            return candidate
    return None


def read_image(path: Path, camera: Camera | None = None, rig: Rig | None = None) -> Image:
    """A colour image (BGR, 8 bits); raises DiagnosticError when it cannot be read or decoded,
    when its header declares another size than the rig's `camera`, or a side over MAX_SIDE:
    both are checked before any pixel is decoded."""
    try:
        data = read_bytes(path, shown(path), IMAGE_LIMIT)
    except DiagnosticError as exc:
        message = exc.diagnostics[0].message
        raise DiagnosticError([error("E603", f"image {message}", file=shown(path))]) from None
    declared = declared_size(data[:HEADER_BYTES])
    if declared is not None and camera is not None and rig is not None:
        _check_size(path, declared, camera, rig)
    if declared is not None and max(declared) > MAX_SIDE:
        raise DiagnosticError(
            [
                error(
                    "E603",
                    f"image `{shown(path)}` declares {declared[0]}×{declared[1]} pixels, more "
                    f"than the {MAX_SIDE}×{MAX_SIDE} limit",
                    file=shown(path),
                )
            ]
        )
    image = decode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        raise DiagnosticError(
            [error("E603", f"image `{shown(path)}` is corrupt or not an image", file=shown(path))]
        )
    return np.asarray(image, dtype=np.uint8)


def camera_images(folder: Path, rig: Rig, keyframe: int) -> list[Image]:
    """One image per rig camera, in rig order; every problem reported in one go (the missing
    images in one diagnostic: a keyframe without its folder would repeat it per camera)."""
    problems: list[Diagnostic] = []
    missing: list[str] = []
    images: list[Image] = []
    base = folder / str(keyframe)
    for camera in rig.cameras:
        path = find_image(base / camera.name)
        if path is None:
            missing.append(camera.name)
            continue
        try:
            image = read_image(path, camera, rig)
            height, width = image.shape[:2]
            _check_size(path, (width, height), camera, rig)
        except DiagnosticError as exc:
            problems.extend(exc.diagnostics)
            continue
        images.append(image)
    if missing:
        problems.insert(0, _missing_cameras(base, keyframe, missing, len(rig.cameras)))
    if problems:
        raise DiagnosticError(problems)
    return images


def _missing_cameras(base: Path, keyframe: int, missing: list[str], cameras: int) -> Diagnostic:
    names = ", ".join(f"`{name}`" for name in missing)
    if len(missing) == cameras:
        what = f"no camera image ({names})"
    else:
        what = f"no image for camera{'s' if len(missing) > 1 else ''} {names}"
    expected = shown(base / f"{missing[0]}.png")
    return error(
        "E602",
        f"keyframe {keyframe} has {what}",
        file=shown(base) if len(missing) > 1 else expected,
        notes=(
            f"expected `{shown(base)}/<camera name>.png` (or `.jpg`) for each camera, "
            f"e.g. `{expected}`",
        ),
    )


def _check_size(path: Path, size: tuple[int, int], camera: Camera, rig: Rig) -> None:
    if size == (camera.width, camera.height):
        return
    raise DiagnosticError(
        [
            error(
                "E604",
                f"image `{shown(path)}` is {size[0]}×{size[1]} but the rig says camera "
                f"`{camera.name}` is {camera.width}×{camera.height}",
                file=shown(path),
                notes=(f"camera `{camera.name}` is at {shown(rig.source)}:{camera.line}",),
            )
        ]
    )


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
