"""A second round of a landmark search, from the landmark's own sightings (automatic query
expansion, as in Chum et al., "Total Recall", ICCV 2007).

One crop shows the landmark from one place. A far or oblique view keeps too few inliers with
it, but often matches a sighting found from nearer that place: the object seen from another
side or distance. So the best sightings of the first round become crops of their own and are
looked for in the images the first round did not find the landmark in. Only sightings that
cannot be doubted are used (many inliers, the whole object inside the image), and only a few,
from keyposes as far as possible from the declaration and from each other, since a seed next
to the declared keyframe sees what the declared crop sees. There is one round: a seed's own
sightings seed nothing, so an error cannot travel from sighting to sighting.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from navlang.pano.features import Features

# Seeds per landmark: a third found one more sighting in 210 on the sample worlds and cost
# as much matching time as the second (docs/performance.md).
SEEDS = 2
SEED_INLIERS = 15
# A seed this close (metres) to the declaration or another seed sees nothing new.
SEED_APART = 1.0


@dataclass(frozen=True)
class Candidate:
    """A first-round sighting as a possible seed: where, its box and its inliers."""

    keyframe: int
    camera: int | None
    bbox: tuple[int, int, int, int]
    inliers: int


def choose_seeds(
    found: list[Candidate],
    declared: int,
    position: dict[int, np.ndarray],
    sizes: dict[tuple[int, int | None], tuple[int, int]],
) -> list[Candidate]:
    """Up to SEEDS sightings to search from: each the sound one whose keypose is furthest from
    the declared keyframe's and the seeds chosen before it (more inliers, then the lower
    keyframe and camera, break ties)."""
    if declared not in position:  # a keyframe the pose graph lacks: nowhere to measure from
        return []
    sound = [c for c in found if c.inliers >= SEED_INLIERS and _inside(c, sizes)]
    chosen: list[Candidate] = []
    origins = [position[declared]]
    while sound and len(chosen) < SEEDS:

        def apart(c: Candidate) -> float:
            return min(float(np.linalg.norm(position[c.keyframe] - o)) for o in origins)

        best = min(sound, key=lambda c: (-apart(c), -c.inliers, c.keyframe, c.camera or 0))
        if apart(best) < SEED_APART:
            break
        chosen.append(best)
        origins.append(position[best.keyframe])
        sound.remove(best)
    return chosen


def _inside(found: Candidate, sizes: dict[tuple[int, int | None], tuple[int, int]]) -> bool:
    """Whether the box keeps off the image's edges: a box cut by them shows part of the
    object, and is the outline extrapolated past what the image shows."""
    x, y, w, h = found.bbox
    width, height = sizes[(found.keyframe, found.camera)]
    return x > 0 and y > 0 and x + w < width and y + h < height


@dataclass(frozen=True)
class Kept:
    """An image's features kept for the second round: only the keypoints whose colour bin a
    crop of the landmarks' colours can match (recognise.find looks at no other), so a search
    from seeds gives what it would on the whole image; descriptors as bytes (SIFT's are whole
    numbers 0 … 255), a quarter of their size in float32."""

    points: np.ndarray
    descriptors: np.ndarray  # uint8
    colours: np.ndarray
    colour_map: np.ndarray
    size: tuple[int, int]

    def features(self) -> Features:
        descriptors = self.descriptors.astype(np.float32)
        return Features(self.points, descriptors, self.colours, self.colour_map, self.size)


def restrict(features: Features, colours: np.ndarray) -> Kept:
    """The part of an image's features that crops of `colours` can match."""
    keep = np.isin(features.colours, colours)
    return Kept(
        features.points[keep],
        features.descriptors[keep].astype(np.uint8),
        features.colours[keep],
        features.colour_map,
        features.size,
    )
