"""Which landmark each keyframe camera of a sample world shows, from the ray caster's
object-id buffer: the ground truth `benchmarks/bench_recognition.py` scores
`navlang landmark find` against.

The drive and the scene are rebuilt from the seed exactly as `generate` builds them (the same
Generator, drawn in the same order), so the buffers belong to the images `generate` renders.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from navlang.samples.drive import drive
from navlang.samples.generate import DEFAULT_SEED, PLANS
from navlang.samples.raycast import bounding_box, scene, trace
from navlang.samples.rig import ring


@dataclass(frozen=True)
class Seen:
    """Landmark `name` in keyframe `keyframe`'s camera `camera`: the share of the image's
    pixels it covers and the box [x, y, w, h] of those pixels."""

    name: str
    keyframe: int
    camera: int
    coverage: float
    bbox: tuple[int, int, int, int]


def visibility(
    kind: str, seed: int = DEFAULT_SEED, keyframes: Iterable[int] | None = None
) -> list[Seen]:
    """Every (landmark, keyframe, camera) where the landmark shows, in that order of loops
    (keyframe, camera, landmark); only in `keyframes` when given."""
    plan = PLANS[kind]()
    rng = np.random.default_rng(seed)
    result = drive(plan, rng)
    world = scene(plan, rng)
    cameras = ring()
    out = []
    every = range(result.truth.shape[0])
    for keyframe in every if keyframes is None else sorted(set(keyframes) & set(every)):
        x, y, heading = (float(v) for v in result.truth[keyframe])
        for index, camera in enumerate(cameras):
            hits = trace(world, (x, y, heading), plan.camera_height, camera)
            buffer = hits.landmarks(world)
            for landmark, name in enumerate(world.names):
                box = bounding_box(buffer, landmark)
                if box is None:
                    continue
                coverage = float((buffer == landmark).mean())
                out.append(Seen(name, keyframe, index, coverage, box))
    return out
