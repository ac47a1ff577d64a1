"""Finding a landmark's crop in another image: k = 2 nearest-neighbour matching of SIFT
descriptors with Lowe's ratio test, among keypoints of about the same colour, then a
homography fitted with MAGSAC++ (OpenCV's USAC_MAGSAC, seeded) and acceptance by the number
and share of inliers and by the shape the homography gives the crop. docs/panorama.md
("Finding a landmark") says why each number is what it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from navlang.pano.features import (
    CELL,
    CHROMA_BINS,
    CROP_FEATURES,
    CROP_SCALE,
    Features,
    describe,
    near_colours,
)

# A ground robot mostly sees a landmark again from the side: its image is narrower, as if
# squeezed horizontally. The crop is also described squeezed by these factors, across and
# down (affine simulation, as in ASIFT): by 2 across for side views; by 2 down for a crop
# taken close up, looking up or down at the object, which a far keypose sees level. (A 4×
# squeeze found one sighting more in 210 for a quarter more matching time once the second
# round, expand.py, finds the very oblique views from nearer ones.)
TILTS = ((1.0, 1.0), (2.0, 1.0), (1.0, 2.0))
# A sighting used as a crop (expand.py) was seen from further and more from the side already:
# without the vertical squeeze it found as much, in less time.
SIGHTING_TILTS = TILTS[:2]
# The crop is also described at these sizes: a keyframe far from the landmark shows it smaller
# than SIFT's scale invariance carries the crop's finest detail.
SCALES = (1.0, 0.5, 0.25)
RATIO = 0.85  # Lowe's test: best distance below this share of the second best
MIN_INLIERS = 8
MIN_INLIER_RATIO = 0.05  # inliers / matches that passed the ratio test
# A crop with fewer features is too plain (a blank wall) to be found reliably.
MIN_CROP_FEATURES = 40
REPROJECTION = 4.0  # pixels of the full-size image
# MAGSAC++ iterations per fit: 10,000 found one more sighting in 210 and cost precision.
ITERATIONS = 2000
SEED = 16
# The crop may appear at most this many times larger or smaller (in area) than declared.
MAX_AREA_CHANGE = 64.0
# The found region's colours must overlap the crop's by this share (histogram intersection).
MIN_COLOUR_AGREEMENT = 0.5
# Cells (CELL × CELL pixels) of the crop's dominant colours an image needs to be searched.
MIN_COLOUR_CELLS = 48
# Inliers must spread over this share of the crop's width or height, not sit in one spot.
MIN_SPREAD = 0.2

Box = tuple[int, int, int, int]


@dataclass(frozen=True)
class Match:
    """Where the crop was found: `bbox` [x, y, w, h] in the image's pixels (the crop's
    outline through the homography, clipped to the image), with the score."""

    bbox: Box
    inliers: int
    ratio: float  # inliers / ratio-test matches, rounded to 3 decimals


@dataclass(frozen=True)
class Crop:
    """The landmark's crop: its features (in crop pixels), size, and the colour bins near
    its dominant colours (an image without them cannot hold it)."""

    features: Features
    width: int
    height: int
    dominant: np.ndarray
    near: np.ndarray  # the colour bins within one step of one of its keypoints' colours

    @property
    def textured(self) -> bool:
        return len(self.features) >= MIN_CROP_FEATURES


def make_crop(image: np.ndarray, tilts: tuple[tuple[float, float], ...] = TILTS) -> Crop:
    """The crop's features: of the crop itself and of its copies squeezed by `tilts`, all in
    the crop's own pixels."""
    height, width = image.shape[:2]
    parts = []
    for scale in SCALES:
        for across, down in tilts:
            narrow = max(1, round(width * scale / across))
            low = max(1, round(height * scale / down))
            squeezed = (
                image
                if (narrow, low) == (width, height)
                else cv2.resize(image, (narrow, low), interpolation=cv2.INTER_AREA)
            )
            part = describe(squeezed, CROP_SCALE, CROP_FEATURES)
            factor = np.array([width / narrow, height / low], np.float32)
            parts.append(((part.points + 0.5) * factor - 0.5, part))
    features = Features(
        np.concatenate([points for points, _ in parts]).astype(np.float32),
        np.concatenate([part.descriptors for _, part in parts]),
        np.concatenate([part.colours for _, part in parts]),
        parts[0][1].colour_map,
        (width, height),
    )
    dominant = near_colours(_dominant(features.colour_map))
    return Crop(features, width, height, dominant, near_colours(features.colours))


def _dominant(colour_map: np.ndarray) -> np.ndarray:
    """The fewest colour bins that hold half the crop's cells."""
    bins, counts = np.unique(colour_map.astype(np.int64), return_counts=True)
    order = np.lexsort((bins, -counts))
    enough = int(np.searchsorted(np.cumsum(counts[order]), counts.sum() / 2)) + 1
    return bins[order[:enough]].astype(np.int16)


def sighting_crop(image: np.ndarray, declared: Crop) -> Crop:
    """A sighting's pixels as another crop of the declared one's landmark: only its keypoints
    of the declared crop's colours (the box around a sighting also holds what is behind the
    object), and the declared crop's colours decide which images can hold it."""
    crop = make_crop(image, SIGHTING_TILTS)
    keep = np.isin(crop.features.colours, declared.near)
    part = crop.features
    features = Features(
        part.points[keep], part.descriptors[keep], part.colours[keep], part.colour_map, part.size
    )
    return Crop(features, crop.width, crop.height, declared.dominant, declared.near)


def may_hold(crop: Crop, image: Features) -> bool:
    """Whether the image has enough of the crop's dominant colours to hold it at all."""
    return int(image.colour_cells[crop.dominant].sum()) >= MIN_COLOUR_CELLS


def find(crop: Crop, image: Features) -> Match | None:
    """The crop in the image whose features are `image`, or None."""
    if not crop.textured or not may_hold(crop, image):
        return None
    candidates = np.flatnonzero(np.isin(image.colours, crop.near))
    if candidates.size < 2:
        return None
    # Only crop keypoints with an image keypoint of about their colour can match at all; the
    # others would only cost distances (most of a warm search's time is this matching).
    queries = np.flatnonzero(
        np.isin(crop.features.colours, near_colours(image.colours[candidates]))
    )
    if queries.size < MIN_INLIERS:
        return None
    good = _ratio_matches(
        crop.features.descriptors[queries], image.descriptors[candidates], queries, candidates
    )
    if len(good) < MIN_INLIERS:
        return None
    source = crop.features.points[[q for q, _ in good]]
    target = image.points[[t for _, t in good]]
    cv2.setRNGSeed(SEED)
    homography, mask = cv2.findHomography(
        source, target, cv2.USAC_MAGSAC, REPROJECTION, maxIters=ITERATIONS, confidence=0.999
    )
    if homography is None or mask is None:
        return None
    inside = mask.ravel().astype(bool)
    inliers = int(inside.sum())
    ratio = inliers / len(good)
    if inliers < MIN_INLIERS or ratio < MIN_INLIER_RATIO:
        return None
    quad = _outline(homography, crop)
    if quad is None:
        return None
    # In the crop and in the outline the crop has in the image: a far sighting is small, and
    # an outline far larger than its inliers is a homography extrapolated from one spot.
    outline = quad.max(axis=0) - quad.min(axis=0)
    if not (
        _spread(source[inside], (crop.width, crop.height))
        and _spread(target[inside], (float(outline[0]), float(outline[1])))
    ):
        return None
    if colour_agreement(crop, image, quad) < MIN_COLOUR_AGREEMENT:
        return None
    bbox = _clipped_box(quad, image.size)
    if bbox is None:
        return None
    return Match(bbox, inliers, round(ratio, 3))


def _ratio_matches(
    query: np.ndarray, train: np.ndarray, query_ids: np.ndarray, train_ids: np.ndarray
) -> list[tuple[int, int]]:
    """(query id, train id) of the query descriptors whose nearest train descriptor passes
    Lowe's ratio test against the second nearest, one to one.

    Brute force by one matrix product: SIFT descriptors are whole numbers up to 255, so every
    sum here (at most 2 · 128 · 255² < 2²⁴ in size) is exact in float32 whatever the order of
    the sums, and the result is the same on every machine; it is several times faster than
    OpenCV's BFMatcher at these sizes, and matching is most of a warm search."""
    none = np.zeros((0, 0), np.float32)  # gemm's added term, unused with beta 0
    # |t|² - 2 q·t: a query's own |q|² orders nothing, so it is added to its two nearest only.
    partial = np.asarray(cv2.gemm(query, train, -2.0, none, 0.0, flags=cv2.GEMM_2_T))
    partial += np.einsum("ij,ij->i", train, train)[None, :]
    own = np.einsum("ij,ij->i", query, query)
    rows = np.arange(query.shape[0])
    # The two nearest (argmin takes the lowest index among equals, so ties break the same way).
    first = partial.argmin(axis=1)
    best = np.sqrt(own + partial[rows, first])
    partial[rows, first] = np.inf
    passed = best < RATIO * np.sqrt(own + partial.min(axis=1))
    return _one_to_one(
        [
            (float(d), int(query_ids[q]), int(train_ids[t]))
            for d, q, t in zip(best[passed], rows[passed], first[passed], strict=True)
        ]
    )


def _one_to_one(matches: list[tuple[float, int, int]]) -> list[tuple[int, int]]:
    """Each image keypoint kept for its closest crop keypoint only: many crop points on one
    image point (a plain patch) would let RANSAC fold the whole crop onto that point."""
    best: dict[int, tuple[float, int]] = {}
    for distance, query, train in matches:
        if train not in best or (distance, query) < best[train]:
            best[train] = (distance, query)
    return sorted((query, train) for train, (_, query) in best.items())


def _spread(points: np.ndarray, size: tuple[float, float]) -> bool:
    """Inliers on a real sighting cover part of the object (of `size` width and height),
    not a handful of pixels."""
    extent = points.max(axis=0) - points.min(axis=0)
    return bool(extent[0] >= MIN_SPREAD * size[0] or extent[1] >= MIN_SPREAD * size[1])


def _outline(homography: np.ndarray, crop: Crop) -> np.ndarray | None:
    """The crop's outline mapped into the image (4 × 2): None when the homography folds it,
    turns it inside out or scales it beyond reason."""
    w, h = crop.width, crop.height
    # The outline of pixels 0 … w-1 (centres at integers), so a box maps to itself.
    corners = np.array([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, h - 0.5], [-0.5, h - 0.5]])
    ones = np.ones((4, 1))
    mapped = np.hstack([corners, ones]) @ homography.T
    if not (mapped[:, 2] > 1e-9).all():  # part of the outline behind the camera
        return None
    quad = mapped[:, :2] / mapped[:, 2:3]
    if not np.isfinite(quad).all():
        return None
    area = _signed_area(quad)
    change = area / (w * h)
    if not (1.0 / MAX_AREA_CHANGE <= change <= MAX_AREA_CHANGE):
        return None
    if not cv2.isContourConvex(quad.astype(np.float32)):
        return None
    return quad


def _clipped_box(quad: np.ndarray, size: tuple[int, int]) -> Box | None:
    width, height = size
    x0 = max(0, int(np.floor(quad[:, 0].min() + 0.5)))
    y0 = max(0, int(np.floor(quad[:, 1].min() + 0.5)))
    x1 = min(width, int(np.floor(quad[:, 0].max() + 0.5)))
    y1 = min(height, int(np.floor(quad[:, 1].max() + 0.5)))
    if x1 <= x0 or y1 <= y0:
        return None
    return x0, y0, x1 - x0, y1 - y0


def _signed_area(quad: np.ndarray) -> float:
    """Positive when the corners keep the crop's clockwise order on screen (y down)."""
    x, y = quad[:, 0], quad[:, 1]
    return float(0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def _histogram(bins: np.ndarray) -> np.ndarray:
    """A normalised colour histogram, each bin spread over its neighbours so that a small
    change of light does not move colour into a bin the other side lacks."""
    counts = np.bincount(bins.astype(np.int64).ravel(), minlength=CHROMA_BINS * CHROMA_BINS)
    grid = counts.reshape(CHROMA_BINS, CHROMA_BINS).astype(np.float64)
    smooth = cv2.blur(grid, (3, 3), borderType=cv2.BORDER_CONSTANT)
    total = smooth.sum()
    return smooth / total if total > 0 else smooth


def colour_agreement(crop: Crop, image: Features, quad: np.ndarray) -> float:
    """Histogram intersection (0 … 1) of the crop's colours and those of the image's cells
    inside `quad` (cells outside the image do not count)."""
    rows, cols = image.colour_map.shape
    centres_x = (np.arange(cols) + 0.5) * CELL - 0.5
    centres_y = (np.arange(rows) + 0.5) * CELL - 0.5
    x0, y0 = quad.min(axis=0)
    x1, y1 = quad.max(axis=0)
    c0, c1 = np.searchsorted(centres_x, [x0, x1])
    r0, r1 = np.searchsorted(centres_y, [y0, y1])
    if c1 <= c0 or r1 <= r0:
        return 0.0
    gx, gy = np.meshgrid(centres_x[c0:c1], centres_y[r0:r1])
    outline = quad.astype(np.float32).reshape(-1, 1, 2)
    inside = np.array(
        [
            cv2.pointPolygonTest(outline, (float(x), float(y)), False) >= 0
            for x, y in zip(gx.ravel(), gy.ravel(), strict=True)
        ]
    )
    region = image.colour_map[r0:r1, c0:c1].ravel()[inside]
    if region.size == 0:
        return 0.0
    ours = _histogram(crop.features.colour_map)
    theirs = _histogram(region)
    return float(np.minimum(ours, theirs).sum())
