"""The `seen_from` list of a landmark entry: where `navlang landmark find --save` found the
landmark's crop in the world's keyframe images (docs/formats.md, "Landmark file").

```yaml
    seen_from:
      - {keyframe: 11, camera: 0, bbox: [155, 105, 121, 152], inliers: 40, ratio: 0.62}
```

Only read here; no numpy, since `navlang check` reads it to warn about two names for one object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

KEYS = ("keyframe", "camera", "bbox", "inliers", "ratio")


@dataclass(frozen=True)
class SeenFrom:
    """One sighting; `line` is the 1-based line of its list item in the landmark file."""

    keyframe: int
    camera: int | None
    bbox: tuple[float, float, float, float]
    inliers: int
    ratio: float
    line: int


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and abs(value) < 2**63


def _item(item: Any, line: int) -> tuple[str | None, SeenFrom | None]:
    if not isinstance(item, dict):
        return "must list mappings like `{keyframe: 3, camera: 0, bbox: [x, y, w, h]}`", None
    unknown = sorted(str(k) for k in item if k not in KEYS)
    if unknown:
        return f"has an unknown key `{unknown[0]}` (keys: {', '.join(KEYS)})", None
    keyframe: Any = item.get("keyframe")
    camera: Any = item.get("camera")
    if not _whole(keyframe):
        return "needs a whole-number `keyframe` in every item", None
    if camera is not None and not (_whole(camera) and camera >= 0):
        return "needs `camera` to be a whole number >= 0", None
    box = item.get("bbox")
    if not (
        isinstance(box, list)
        and len(box) == 4
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in box)
        and all(math.isfinite(v) for v in box)
        and box[2] > 0
        and box[3] > 0
    ):
        return "needs `bbox: [x, y, w, h]` with positive width and height in every item", None
    inliers, ratio = item.get("inliers", 0), item.get("ratio", 0.0)
    if not (_whole(inliers) and inliers >= 0):
        return "needs `inliers` to be a whole number >= 0", None
    if not (isinstance(ratio, int | float) and not isinstance(ratio, bool) and 0 <= ratio <= 1):
        return "needs `ratio` to be a number from 0 to 1", None
    bbox = (float(box[0]), float(box[1]), float(box[2]), float(box[3]))
    return None, SeenFrom(int(keyframe), camera, bbox, int(inliers), float(ratio), line)


def check_seen_from(value: Any) -> tuple[str | None, Any]:
    """The landmark reader's check of a `seen_from` value: (problem, tuple of SeenFrom)."""
    if value is None:
        return None, ()
    if not isinstance(value, list):
        return "must be a list of sightings", None
    out = []
    for index, item in enumerate(value):
        problem, sighting = _item(item, _line(value, index))
        if problem:
            return f"{problem} (item {index + 1})", None
        out.append(sighting)
    return None, tuple(out)


def bad_item(value: Any) -> int | None:
    """The index of the first item of a `seen_from` list that `check_seen_from` rejects."""
    if not isinstance(value, list):
        return None
    return next(
        (i for i, item in enumerate(value) if _item(item, _line(value, i))[0] is not None), None
    )


def _line(items: Any, index: int) -> int:
    # ruamel's round-trip lists know each item's line; a plain list (tests) does not.
    where = getattr(items, "lc", None)
    return int(where.item(index)[0]) + 1 if where is not None else 0
