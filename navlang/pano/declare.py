"""Declaring a landmark from a box in a keyframe: the crop, its thumbnail and the new landmark
file text. `navlang landmark add` and the studio both save landmarks through here, so a box
means the same entry whichever face drew it; each face says how the box was given and turns
the errors into its own kind of failure."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.files import write_atomic
from navlang.names import normal_name
from navlang.pano import boxes
from navlang.pano.images import encode
from navlang.pano.keyframe import Keyframe, open_keyframe
from navlang.pano.thumbnail import thumbnail_name
from navlang.world.files import display_name
from navlang.world.landmark_edit import set_landmark, world_for_edit
from navlang.world.settings import WorldConfig

# The entry's fields, the crop, and the warnings of placing the box in a keyframe.
Located = tuple[dict[str, Any], Any, list[Diagnostic]]


@dataclass(frozen=True)
class Declaration:
    """What saving the landmark writes: the landmark file's new text and the thumbnail."""

    name: str
    landmark_file: Path
    text: str
    thumbnail: Path
    image: bytes
    entry: dict[str, Any]
    warnings: list[Diagnostic]
    # The thumbnail of the entry this one replaces, when no other entry uses it.
    replaced: Path | None = None

    def write(self) -> None:
        """The new thumbnail first, under a name the old entry does not use, then the landmark
        file, then the old thumbnail goes: an interruption at any point leaves an entry whose
        box and crop agree (the old pair, or the new one, at worst beside an unused file)."""
        write_atomic(self.thumbnail, self.image, parents=True)
        write_atomic(self.landmark_file, self.text)
        if self.replaced is not None and self.replaced != self.thumbnail:
            self.replaced.unlink(missing_ok=True)


def name_problem(name: str) -> str | None:
    """Why `name` cannot be a landmark name, or None."""
    if not name.strip() or any(ord(c) < 32 for c in name):
        return "a landmark name must be non-empty and on one line"
    return None


def landmark_file(config: WorldConfig) -> Path:
    """The world's landmark file; E605 when `world.toml` names none."""
    if config.landmarks is None:
        raise DiagnosticError(
            [
                error(
                    "E605",
                    "the world has no landmark file",
                    file=config.path.as_posix(),
                    help='add `landmarks = "landmarks.yaml"` to `world.toml`',
                )
            ]
        )
    path: Path = config.landmarks
    return path


def locate_pano_box(keyframe: Keyframe, box: boxes.PanoBox) -> Located:
    """A panorama box (already checked with `box.problem()`) placed in the keyframe: in the
    camera that sees most of it, or in the keyframe's own panorama image."""
    if keyframe.panorama is not None:
        height, width = keyframe.panorama.shape[:2]
        bbox = boxes.panorama_pixel_box(box, width, height)
        entry = {"keyframe": keyframe.id, "camera": None, "bbox": list(bbox)}
        return entry, boxes.crop(keyframe.panorama, bbox, wrap=True), []
    rig = keyframe.rig
    assert rig is not None  # a keyframe holds either a panorama or the rig's images
    found, warnings = boxes.map_box(rig, box)
    entry = {"keyframe": keyframe.id, "camera": found.camera, "bbox": list(found.bbox)}
    return entry, boxes.crop(keyframe.images[found.camera], found.bbox), warnings


def declare(
    config: WorldConfig,
    name: str,
    keyframe_id: int,
    locate: Callable[[Keyframe], Located],
    *,
    label: str | None = None,
    replace: bool = False,
) -> Declaration:
    """The landmark `name` cropped from keyframe `keyframe_id` by `locate`; nothing is written.
    Raises DiagnosticError for a broken world, an unknown keyframe, a box no camera can take
    or a name that exists (without `replace`)."""
    path = landmark_file(config)
    # The new landmark's keyframe must be a node of the pose graph.
    world, text = world_for_edit(config)
    if not bool((world.posegraph.ids == keyframe_id).any()):
        raise DiagnosticError(
            [
                error(
                    "E617",
                    f"keyframe {keyframe_id} is not a vertex of the pose graph",
                    file=display_name(config.posegraph),
                    help="a keyframe is the id of the keypose whose images it holds",
                )
            ]
        )
    entry, crop, warnings = locate(open_keyframe(config, keyframe_id))
    old = world.landmarks.get(normal_name(name)) if replace else None
    old_thumbnail = old.thumbnail if old is not None else None
    relative = f"thumbnails/{thumbnail_name(name, _file_name(old_thumbnail))}"
    entry["thumbnail"] = relative
    if label is not None:
        entry["label"] = label
    new_text = set_landmark(text, display_name(path), name, entry, replace=replace)
    thumbnail = path.parent / relative
    # Only a file of our own naming for this landmark is removed, never one the user named.
    ours = {f"thumbnails/{thumbnail_name(name, taken)}" for taken in (None, thumbnail_name(name))}
    shared = {lm.thumbnail for other, lm in world.landmarks.items() if other != name}
    replaced = (
        path.parent / old_thumbnail
        if old_thumbnail in ours and old_thumbnail not in shared
        else None
    )
    return Declaration(
        name, path, new_text, thumbnail, encode(crop, thumbnail), entry, warnings, replaced
    )


def _file_name(relative: str | None) -> str | None:
    """The file name of a thumbnail path as the landmark file writes it (`thumbnails/x.png`)."""
    return None if relative is None else relative.replace("\\", "/").rsplit("/", 1)[-1]
