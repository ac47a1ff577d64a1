"""What an editor shows about a landmark: its node, position, roadmap component, keyframe and
camera box, where the landmark file defines it, and a small picture of its crop. Worked out once
per loaded world and kept with it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from navlang.diagnostics import DiagnosticError
from navlang.names import normal_name
from navlang.source import Span
from navlang.workspace.worlds import WorldState

THUMBNAIL_WIDTH = 160


@dataclass(frozen=True)
class LandmarkFacts:
    """`name` as the landmark file spells it; `position` in frame coordinates; `component`
    the roadmap part the node is in (None when the roadmap lacks the node); `definition` the
    name's span in the landmark file; `thumbnail` the crop file the entry names, if it exists."""

    name: str
    node: int
    position: tuple[float, float, float] | None
    component: int | None
    keyframe: int | None
    camera: int | None
    bbox: tuple[float, float, float, float] | None
    label: str | None
    definition: Span | None
    thumbnail: Path | None


def landmark_facts(state: WorldState) -> dict[str, LandmarkFacts]:
    """Normal form of each name -> its facts, in landmark-file order; empty until the world is
    loaded (`load_parts`)."""
    cached = state.memo.get("facts")
    if isinstance(cached, dict):
        return cached
    if state.world is None or state.roadmap is None:
        return {}
    from navlang.roadmap.components import components

    world, roadmap = state.world, state.roadmap
    labels, _ = components(roadmap)
    spans = state.table.spans if state.table is not None else {}
    folder = state.landmark_file.parent if state.landmark_file is not None else state.folder
    facts: dict[str, LandmarkFacts] = {}
    for key, mark in world.landmarks.items():
        present = roadmap.has_node(mark.node)
        index = roadmap.index(mark.node) if present else None
        position = None
        if index is not None:
            x, y, z = (float(c) for c in roadmap.positions[index])
            position = (x, y, z)
        thumbnail = folder / mark.thumbnail if mark.thumbnail else None
        facts[normal_name(key)] = LandmarkFacts(
            name=mark.name,
            node=mark.node,
            position=position,
            component=int(labels[index]) if index is not None else None,
            keyframe=mark.keyframe,
            camera=mark.camera,
            bbox=mark.bbox,
            label=mark.label,
            definition=spans.get(normal_name(key)),
            thumbnail=thumbnail if thumbnail is not None and thumbnail.is_file() else None,
        )
    state.memo["facts"] = facts
    return facts


def crop_jpeg(state: WorldState, facts: LandmarkFacts) -> bytes | None:
    """A JPEG at most THUMBNAIL_WIDTH wide of the landmark: its thumbnail file, else its box cut
    from the keyframe's camera image. None when the world has neither (or they do not read)."""
    key = f"crop:{normal_name(facts.name)}"
    if key not in state.memo:
        state.memo[key] = _crop(state, facts)
    found = state.memo[key]
    return found if isinstance(found, bytes) else None


def _crop(state: WorldState, facts: LandmarkFacts) -> bytes | None:
    import cv2

    from navlang.pano.images import encode, find_image, read_image
    from navlang.pano.keyframe import world_rig

    config = state.config
    image: Any
    try:
        if facts.thumbnail is not None:
            image = read_image(facts.thumbnail)
        elif (
            config is not None
            and config.keyframes is not None
            and config.rig is not None
            and facts.keyframe is not None
            and facts.camera is not None
            and facts.bbox is not None
        ):
            cameras = world_rig(config).cameras
            if not 0 <= facts.camera < len(cameras):
                return None
            found = find_image(config.keyframes / str(facts.keyframe) / cameras[facts.camera].name)
            if found is None:
                return None
            whole = read_image(found)
            x, y, w, h = (round(v) for v in facts.bbox)
            image = whole[max(0, y) : max(0, y + h), max(0, x) : max(0, x + w)]
        else:
            return None
    except DiagnosticError:
        return None
    if image.size == 0:
        return None
    if image.shape[1] > THUMBNAIL_WIDTH:
        height = max(1, round(image.shape[0] * THUMBNAIL_WIDTH / image.shape[1]))
        image = cv2.resize(image, (THUMBNAIL_WIDTH, height), interpolation=cv2.INTER_AREA)
    return encode(image, Path("crop.jpg"))
