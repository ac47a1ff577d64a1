"""Finding landmarks in every keyframe image of a world (`navlang landmark find`).

Each keyframe camera image is described once (or taken from the feature cache by its bytes);
each landmark's crop is then matched against all of them. A keyframe without an image folder
is simply not searched (sample worlds render only some); an image that cannot be read is
reported and skipped, so one bad file does not hide every other sighting.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from navlang.diagnostics import Diagnostic, DiagnosticError, warning
from navlang.pano import boxes
from navlang.pano import images as img
from navlang.pano.expand import Candidate, Kept, choose_seeds, restrict
from navlang.pano.feature_cache import FeatureCache
from navlang.pano.image_features import KeyframeImage, features_in_order, pixels
from navlang.pano.keyframe import world_rig
from navlang.pano.recognise import (
    MIN_CROP_FEATURES,
    Box,
    Crop,
    Match,
    find,
    make_crop,
    may_hold,
    sighting_crop,
)
from navlang.source import Span
from navlang.world.model import Landmark, Rig, World

# Sightings from keyposes further apart than this (metres, with no sighting between) are
# likely two objects that look alike.
FAR_APART = 10.0


@dataclass(frozen=True)
class Sighting:
    """The landmark found in keyframe `keyframe`'s image of camera `camera` (None in a
    panorama world) at `bbox`; `distance` is metres from that keypose to the landmark's node."""

    keyframe: int
    camera: int | None
    bbox: tuple[int, int, int, int]
    inliers: int
    ratio: float
    distance: float
    # Found by the second round (expand.py): the (keyframe, camera) of the sighting whose box
    # was the crop; None when the declared crop found it.
    via: tuple[int, int | None] | None = None


@dataclass
class Result:
    """Per landmark searched for (in the order asked) its sightings, sorted by keyframe and
    camera; a landmark with no crop or too plain a crop is not searched (a warning says so)."""

    sightings: dict[str, list[Sighting]] = field(default_factory=dict)
    images: int = 0
    keyframes: int = 0
    diagnostics: list[Diagnostic] = field(default_factory=list)


def _images(world: World, rig: Rig | None, problems: list[Diagnostic]) -> Iterator[KeyframeImage]:
    folder = world.config.keyframes
    assert folder is not None  # checked by the caller
    for keyframe in sorted(int(k) for k in world.posegraph.ids):
        if rig is None:
            path = img.find_image(folder / str(keyframe))
            if path is not None:
                yield KeyframeImage(keyframe, None, path)
            continue
        if not (folder / str(keyframe)).is_dir():
            continue
        for index, camera in enumerate(rig.cameras):
            path = img.find_image(folder / str(keyframe) / camera.name)
            if path is not None:
                yield KeyframeImage(keyframe, index, path)
                continue
            try:  # says which file is missing, as every panorama tool does
                pixels(folder, rig, keyframe, index)
            except DiagnosticError as exc:
                problems.extend(exc.diagnostics)


def landmark_crop(world: World, rig: Rig | None, mark: Landmark) -> np.ndarray | None:
    """The pixels of the landmark's box in its keyframe image, or None when the entry has
    no keyframe and box (raises DiagnosticError when that image cannot be read)."""
    if mark.keyframe is None or mark.bbox is None:
        return None
    if rig is not None and (mark.camera or 0) >= len(rig.cameras):
        return None
    camera = None if rig is None else mark.camera or 0
    box = tuple(round(v) for v in mark.bbox)
    return _box_pixels(world, rig, mark.keyframe, camera, (box[0], box[1], box[2], box[3]))


def _box_pixels(
    world: World, rig: Rig | None, keyframe: int, camera: int | None, bbox: Box
) -> np.ndarray:
    folder = world.config.keyframes
    assert folder is not None  # checked by the caller
    x, y, w, h = bbox
    if rig is None:
        return boxes.crop(pixels(folder, rig, keyframe, None), (x, y, w, h), wrap=True)
    return boxes.crop(pixels(folder, rig, keyframe, camera), (max(0, x), max(0, y), w, h))


@dataclass
class _Searched:
    """What the first round keeps for the second: each image's size, and the images some
    crop may be in but was not found in, with only their keypoints of the crops' colours."""

    sizes: dict[tuple[int, int | None], tuple[int, int]] = field(default_factory=dict)
    unfound: list[tuple[KeyframeImage, Kept, frozenset[str]]] = field(default_factory=list)


def search(
    world: World, names: list[str], spans: dict[str, Span], cache: FeatureCache | None
) -> Result:
    """Every sighting of each landmark in `names` (names of `world.landmarks`; `spans` are
    where the landmark file defines them, for the warnings)."""
    rig = None if world.config.keyframes_are_panoramas else world_rig(world.config)
    result = Result()
    crops: dict[str, Crop] = {}
    for name in names:
        mark = world.landmarks[name]
        try:
            pixels = landmark_crop(world, rig, mark)
        except DiagnosticError as exc:
            result.diagnostics.extend(exc.diagnostics)
            continue
        if pixels is None or pixels.size == 0:
            result.diagnostics.append(_no_crop(mark, spans.get(name)))
            continue
        crop = make_crop(pixels)
        if not crop.textured:
            result.diagnostics.append(_plain(mark, spans.get(name), len(crop.features)))
            continue
        crops[name] = crop
    if not crops:  # every landmark asked for was left out, with its warning: read no image
        return result
    found: dict[str, list[Sighting]] = {name: [] for name in crops}
    position = _positions(world)
    searched = _first_round(world, rig, crops, cache, result, found, position)
    if cache is not None:
        cache.trim()
    _second_round(world, rig, crops, searched, result, found, position)
    result.sightings = {name: sorted(s, key=_where) for name, s in found.items()}
    for name in crops:
        far = far_apart(found[name], position)
        if far is not None:
            result.diagnostics.append(_far(world.landmarks[name], spans.get(name), far))
    return result


def _first_round(
    world: World,
    rig: Rig | None,
    crops: dict[str, Crop],
    cache: FeatureCache | None,
    result: Result,
    found: dict[str, list[Sighting]],
    position: dict[int, np.ndarray],
) -> _Searched:
    """Each declared crop in every image, as the images' features arrive."""
    folder = world.config.keyframes
    assert folder is not None  # checked by the caller
    colours = np.unique(np.concatenate([c.near for c in crops.values()] or [np.zeros(0)]))
    searched = _Searched()
    seen_keyframes = set()
    listed = _images(world, rig, result.diagnostics)
    for image, features in features_in_order(folder, rig, listed, cache):
        if isinstance(features, DiagnosticError):
            result.diagnostics.extend(features.diagnostics)
            continue
        result.images += 1
        seen_keyframes.add(image.keyframe)
        searched.sizes[(image.keyframe, image.camera)] = features.size
        unfound = set()
        for name, crop in crops.items():
            match = find(crop, features)
            if match is not None:
                found[name].append(_sighting(world, name, image, match, position))
            elif may_hold(crop, features):
                unfound.add(name)
        if unfound:
            searched.unfound.append((image, restrict(features, colours), frozenset(unfound)))
    result.keyframes = len(seen_keyframes)
    return searched


def _second_round(
    world: World,
    rig: Rig | None,
    crops: dict[str, Crop],
    searched: _Searched,
    result: Result,
    found: dict[str, list[Sighting]],
    position: dict[int, np.ndarray],
) -> None:
    """The crops of each landmark's seeds (expand.py) in the images the first round may have
    missed it in: per image, each seed in turn until one finds it."""
    seeds: dict[str, list[tuple[Candidate, Crop]]] = {}
    for name, declared in crops.items():
        mark = world.landmarks[name]
        assert mark.keyframe is not None  # it has a crop
        candidates = [Candidate(s.keyframe, s.camera, s.bbox, s.inliers) for s in found[name]]
        for seed in choose_seeds(candidates, mark.keyframe, position, searched.sizes):
            try:
                pixels = _box_pixels(world, rig, seed.keyframe, seed.camera, seed.bbox)
            except DiagnosticError as exc:  # read once already; changed since
                result.diagnostics.extend(exc.diagnostics)
                continue
            crop = sighting_crop(pixels, declared)
            if crop.textured:
                seeds.setdefault(name, []).append((seed, crop))
    for image, kept, unfound in searched.unfound:
        wanted = [name for name in seeds if name in unfound]
        if not wanted:
            continue
        features = kept.features()
        for name in wanted:
            for seed, crop in seeds[name]:
                match = find(crop, features)
                if match is not None:
                    via = (seed.keyframe, seed.camera)
                    found[name].append(_sighting(world, name, image, match, position, via))
                    break


def _sighting(
    world: World,
    name: str,
    image: KeyframeImage,
    match: Match,
    position: dict[int, np.ndarray],
    via: tuple[int, int | None] | None = None,
) -> Sighting:
    node = world.landmarks[name].node
    distance = float(np.linalg.norm(position[image.keyframe] - position[node]))
    return Sighting(
        image.keyframe,
        image.camera,
        match.bbox,
        match.inliers,
        match.ratio,
        round(distance, 2) + 0.0,
        via,
    )


def _where(sighting: Sighting) -> tuple[int, int]:
    return sighting.keyframe, -1 if sighting.camera is None else sighting.camera


def _positions(world: World) -> dict[int, np.ndarray]:
    graph = world.posegraph
    return {
        int(k): np.asarray(p, np.float64) for k, p in zip(graph.ids, graph.positions, strict=True)
    }


def far_apart(sightings: list[Sighting], position: dict[int, np.ndarray]) -> list[list[int]] | None:
    """The sightings' keyframes in groups whose keyposes are linked by steps of at most
    FAR_APART metres (single linkage), when there is more than one group; else None."""
    keyframes = sorted({s.keyframe for s in sightings})
    groups: list[list[int]] = []
    for keyframe in keyframes:
        near = [
            g
            for g in groups
            if any(np.linalg.norm(position[keyframe] - position[o]) <= FAR_APART for o in g)
        ]
        merged = [keyframe] + [k for g in near for k in g]
        groups = [g for g in groups if g not in near] + [sorted(merged)]
    if len(groups) < 2:
        return None
    return sorted(groups)


def _no_crop(mark: Landmark, span: Span | None) -> Diagnostic:
    return warning(
        "W632",
        f"landmark `{mark.name}` has no image box to search for",
        span,
        "no `keyframe` with a `bbox`",
        help="give it `keyframe`, `camera` and `bbox` (`navlang landmark add`) to find it "
        "in other keyframes",
    )


def _plain(mark: Landmark, span: Span | None, features: int) -> Diagnostic:
    return warning(
        "W630",
        f"landmark `{mark.name}` has too little texture to be found reliably",
        span,
        "its crop is nearly plain",
        notes=(
            f"its crop in keyframe {mark.keyframe} has {features} image features; "
            f"at least {MIN_CROP_FEATURES} are needed",
        ),
        help="crop a more detailed part of the object, or a larger box, with "
        "`navlang landmark add --replace`",
    )


def _far(mark: Landmark, span: Span | None, groups: list[list[int]]) -> Diagnostic:
    described = "; ".join(
        f"keyframe {g[0]}" if len(g) == 1 else f"keyframes {g[0]}…{g[-1]} ({len(g)})"
        for g in groups
    )
    return warning(
        "W631",
        f"landmark `{mark.name}` is seen from keyposes far apart: likely two objects that "
        "look alike",
        span,
        "seen in more than one place",
        notes=(f"sightings in {len(groups)} places more than {FAR_APART:g} m apart: {described}",),
        help="check the sightings with `navlang landmark show`; crop a part that only this "
        "object has",
    )
