"""Two landmark names for one object, from the `seen_from` lists alone (no images).

When landmark A's crop was found where landmark B was declared (B's keyframe and camera, a
box overlapping B's box), the two crops match each other: likely the same object under two
names. `navlang check` reports it (W370) from the landmark file, so it costs no image work;
the facts are plain data so the landmark-name cache can keep them with the names.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from navlang.diagnostics import Diagnostic, Label, warning
from navlang.source import SourceFile, Span

if TYPE_CHECKING:
    from navlang.world.landmarks import LandmarkEntry

# Boxes overlapping by this intersection over union show the same thing.
SAME_BOX = 0.5


@dataclass(frozen=True)
class SameObject:
    """`found`'s crop was seen at `declared`'s own box; `line` is that sighting's line."""

    found: str
    declared: str
    line: int


def overlap(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """Intersection over union of two [x, y, w, h] boxes."""
    width = min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0])
    height = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    if width <= 0 or height <= 0:
        return 0.0
    inter = width * height
    return inter / (a[2] * a[3] + b[2] * b[3] - inter)


def same_objects(entries: Mapping[str, LandmarkEntry]) -> list[SameObject]:
    """Each pair of names once (the first sighting in file order that shows it)."""
    out: list[SameObject] = []
    pairs: set[frozenset[str]] = set()
    for found, entry in entries.items():
        for sighting in entry.seen_from:
            for declared, other in entries.items():
                if declared == found or other.bbox is None or other.keyframe is None:
                    continue
                # No camera means camera 0 in a rig world, and the panorama in the other.
                if (sighting.keyframe, sighting.camera or 0) != (other.keyframe, other.camera or 0):
                    continue
                if overlap(sighting.bbox, other.bbox) < SAME_BOX:
                    continue
                pair = frozenset((found, declared))
                if pair not in pairs:
                    pairs.add(pair)
                    out.append(SameObject(found, declared, sighting.line))
    return out


def same_object_warnings(
    facts: Iterable[SameObject], source: SourceFile, spans: Mapping[str, Span]
) -> list[Diagnostic]:
    """W370 for each fact, at the sighting's line in the landmark file `source`."""
    out = []
    for fact in facts:
        line = min(max(1, fact.line), source.line_count)
        text = source.line_text(line)
        indent = len(text) - len(text.lstrip())
        start = source.line_starts[line - 1] + indent
        here = source.span(start, start + max(1, len(text.rstrip()) - indent))
        declared = spans.get(fact.declared)
        secondary = [Label(declared, f"`{fact.declared}` is declared here")] if declared else []
        out.append(
            warning(
                "W370",
                f"landmarks `{fact.found}` and `{fact.declared}` look like the same object",
                here,
                f"`{fact.found}` was found where `{fact.declared}` is declared",
                secondary=secondary,
                notes=("found by `navlang landmark find --save`, which matched the crops",),
                help=f"if they are one object, keep one name; otherwise crop a part that only "
                f"`{fact.found}` has and run `navlang landmark find {fact.found} --save` again",
            )
        )
    return out
