"""One keyframe's imagery, whichever way the world stores it: the rig's camera images I_i^k,
or (with `keyframes_are_panoramas`) one equirectangular image from a 360° camera."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from navlang.diagnostics import DiagnosticError, error
from navlang.pano import images as img
from navlang.pano import maps as tables
from navlang.pano.stitch import sample
from navlang.pano.view import resize_panorama, sample_panorama
from navlang.world.model import Rig
from navlang.world.rig import load_rig
from navlang.world.settings import WorldConfig

Image = npt.NDArray[Any]


@dataclass(frozen=True, eq=False)
class Keyframe:
    """Exactly one of `rig` (with `images`, one per camera) and `panorama` is set."""

    id: int
    rig: Rig | None
    images: tuple[Image, ...] = ()
    panorama: Image | None = None

    def build(self, width: int, *, blend: bool = False) -> Image:
        """The panorama texture T^k, width × width / 2."""
        if self.panorama is not None:
            return resize_panorama(self.panorama, width)
        assert self.rig is not None
        return sample(tables.panorama_maps(self.rig, width), self.images, blend=blend)

    def look(self, directions: npt.NDArray[np.float64], *, blend: bool = False) -> Image:
        """The keyframe seen along directions (height, width, 3), straight from its images."""
        if self.panorama is not None:
            return sample_panorama(self.panorama, directions)
        assert self.rig is not None
        return sample(tables.build_maps(self.rig, directions), self.images, blend=blend)


def world_rig(config: WorldConfig) -> Rig:
    """The world's rig; E605 when `world.toml` names none."""
    if config.rig is None:
        raise DiagnosticError(
            [
                error(
                    "E605",
                    "the world has no camera rig",
                    file=img.shown(config.path),
                    help='add `rig = "rig.yaml"` to `world.toml`, or set '
                    "`keyframes_are_panoramas = true`",
                )
            ]
        )
    return load_rig(config.rig, img.shown(config.rig))


def open_keyframe(config: WorldConfig, keyframe: int) -> Keyframe:
    """Load a keyframe's images (and the rig); raises DiagnosticError with every problem."""
    if config.keyframes is None:
        raise DiagnosticError(
            [
                error(
                    "E605",
                    "the world has no keyframe images",
                    file=img.shown(config.path),
                    help='add `keyframes = "keyframes"` to `world.toml`',
                )
            ]
        )
    if config.keyframes_are_panoramas:
        return Keyframe(keyframe, None, panorama=img.panorama_image(config.keyframes, keyframe))
    rig = world_rig(config)
    return Keyframe(keyframe, rig, tuple(img.camera_images(config.keyframes, rig, keyframe)))
