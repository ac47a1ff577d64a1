"""A 2.5-D ray caster: keyframe images of a floor plan seen from one camera of the ring.

One horizontal ray per image column finds every box it crosses (slab test, vectorised over
columns × boxes). Boxes spanning floor to ceiling (walls, pillars) hide everything behind them,
so only the nearest of those counts; lower or higher boxes (signs, doors' lintels, ramp steps,
crates) are tested per pixel against the height the pixel's ray has at that distance, on their
sides, tops and bottoms. Floor and ceiling fill the rest. Besides the colour image the caster
gives an object buffer (the landmark each pixel shows, or -1), from which landmark bounding
boxes are computed.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from navlang.samples.plan import CONCRETE, CURB, WALL, FloorPlan
from navlang.samples.rig import RingCamera

Colour = tuple[int, int, int]  # BGR, as OpenCV writes


@dataclass(frozen=True)
class Material:
    colour: Colour
    alternate: Colour  # the second colour of its texture
    cell: float  # checker cell size, metres (structure only)
    printed: bool = False  # a landmark: an irregular print of its own instead of a checker


FLOOR = "floor"
CEILING = "ceiling"
# Landmarks are saturated and of distinct hues; structure is grey or near-grey, so a
# landmark's colour appears nowhere else in an image.
MATERIALS: dict[str, Material] = {
    FLOOR: Material((118, 124, 130), (88, 94, 100), 1.0),
    CEILING: Material((228, 228, 228), (212, 212, 212), 0.6),
    WALL: Material((200, 210, 216), (186, 196, 202), 0.5),
    CONCRETE: Material((150, 150, 150), (128, 128, 128), 0.3),
    CURB: Material((80, 80, 80), (110, 110, 110), 0.25),
    "door": Material((200, 90, 30), (150, 62, 18), 0.15, printed=True),
    "exit": Material((50, 180, 40), (28, 130, 22), 0.15, printed=True),
    "pillar": Material((20, 120, 240), (12, 84, 190), 0.2, printed=True),
    "sign": Material((20, 220, 240), (12, 168, 196), 0.1, printed=True),
    "corner": Material((200, 40, 200), (150, 22, 150), 0.2, printed=True),
    "object": Material((40, 40, 220), (22, 22, 160), 0.2, printed=True),
    "ramp": Material((220, 200, 40), (170, 148, 22), 0.35, printed=True),
}
NOISE_SIZE = 64
NOISE_TEXELS_PER_METRE = 32
# A landmark's print: value noise (smoothly interpolated random lattices) at these
# frequencies (cycles per metre) and weights, pushed towards its two colours by PRINT_GAIN.
# Irregular at every scale like the paint, labels and wear of a real object, where a checker
# is the same corner everywhere (no local feature can tell one part of it from another);
# each lattice repeats only after PRINT_LATTICE cells, beyond any object's size.
PRINT_FREQUENCIES = (2.0, 4.0, 8.0, 16.0, 32.0)
PRINT_WEIGHTS = (1.0, 0.7, 0.5, 0.4, 0.3)
PRINT_LATTICE = 64
PRINT_GAIN = 2.0
# Faces lit differently so edges read; far surfaces a little darker.
SHADE = {"x": 0.8, "y": 1.0, "top": 1.1, "bottom": 0.75}
DISTANCE_FADE = 0.04

# Face codes in the face buffer.
F_FLOOR, F_CEILING, F_X, F_Y, F_TOP, F_BOTTOM = range(6)

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Scene:
    """A plan's boxes as arrays. `landmark[b]` is the index into `names` of box b's landmark
    (or -1); `material[b]` indexes `MATERIAL_NAMES`."""

    lo: Array  # (n, 3) x0, y0, z0
    hi: Array  # (n, 3) x1, y1, z1
    material: npt.NDArray[np.int64]
    landmark: npt.NDArray[np.int64]
    names: tuple[str, ...]
    ceiling: float
    noise: Array  # (NOISE_SIZE, NOISE_SIZE) brightness factors
    # (materials, octaves, PRINT_LATTICE, PRINT_LATTICE); zeros for unprinted materials
    prints: Array


MATERIAL_NAMES = tuple(MATERIALS)


def scene(plan: FloorPlan, rng: np.random.Generator) -> Scene:
    names = tuple(spec.name for spec in plan.landmarks)
    boxes = plan.boxes
    return Scene(
        lo=np.array([(b.x0, b.y0, b.z0) for b in boxes], dtype=np.float64),
        hi=np.array([(b.x1, b.y1, b.z1) for b in boxes], dtype=np.float64),
        material=np.array([MATERIAL_NAMES.index(b.material) for b in boxes], dtype=np.int64),
        landmark=np.array(
            [names.index(b.material) if b.material in names else -1 for b in boxes],
            dtype=np.int64,
        ),
        names=names,
        ceiling=plan.ceiling,
        noise=rng.uniform(0.95, 1.05, size=(NOISE_SIZE, NOISE_SIZE)),
        prints=_PRINTS,
    )


def _print_lattices(material: str) -> Array:
    """The material's print lattices, the same in every world: seeded by its name, not drawn
    from the world's Generator (whose draws the drive and visibility replay in order)."""
    rng = np.random.default_rng(zlib.crc32(material.encode("utf-8")))
    shape = (len(PRINT_FREQUENCIES), PRINT_LATTICE, PRINT_LATTICE)
    return rng.uniform(-1.0, 1.0, size=shape)


_PRINTS = np.stack(
    [
        _print_lattices(name)
        if MATERIALS[name].printed
        else np.zeros((len(PRINT_FREQUENCIES), PRINT_LATTICE, PRINT_LATTICE))
        for name in MATERIAL_NAMES
    ]
)


@dataclass(frozen=True)
class Hits:
    """What each pixel's ray hits: distance `t` (horizontal metres), `box` index (-1 for
    floor and ceiling), `face` code; and the rays themselves, for shading."""

    t: Array  # (height, width)
    box: npt.NDArray[np.int64]
    face: npt.NDArray[np.int64]
    origin: Array  # (2,)
    direction: Array  # (width, 2)
    slope: Array  # (height, width)
    height: float

    def landmarks(self, scene: Scene) -> npt.NDArray[np.int16]:
        """The object buffer: per pixel the index into `scene.names` of the landmark it
        shows, or -1."""
        shown = np.where(self.box >= 0, scene.landmark[np.maximum(self.box, 0)], -1)
        return shown.astype(np.int16)


def _slabs(
    scene: Scene, boxes: npt.NDArray[np.int64], origin: Array, direction: Array
) -> tuple[Array, Array, npt.NDArray[np.bool_]]:
    """Entry and exit distances (columns × boxes) of each column's horizontal ray, and
    whether it enters through a face perpendicular to x."""
    with np.errstate(divide="ignore", invalid="ignore"):
        safe = np.where(direction == 0.0, 1e-300, direction)
        inverse = 1.0 / safe  # (w, 2)
        near = np.empty((direction.shape[0], boxes.shape[0], 2))
        far = np.empty_like(near)
        for axis in (0, 1):
            a = (scene.lo[boxes, axis][None, :] - origin[axis]) * inverse[:, axis : axis + 1]
            b = (scene.hi[boxes, axis][None, :] - origin[axis]) * inverse[:, axis : axis + 1]
            near[:, :, axis] = np.minimum(a, b)
            far[:, :, axis] = np.maximum(a, b)
    t_near = near.max(axis=2)
    t_far = far.min(axis=2)
    missed = (t_near > t_far) | (t_far <= 0.0)
    t_near = np.where(missed, np.inf, np.maximum(t_near, 0.0))
    return t_near, t_far, near[:, :, 0] >= near[:, :, 1]


def trace(
    scene: Scene, pose: tuple[float, float, float], height: float, camera: RingCamera
) -> Hits:
    """Cast the rays of camera `camera` with the robot at pose (x, y, heading) and its
    cameras `height` above the floor."""
    x, y, heading = pose
    origin = np.array([x, y])
    angle = heading - camera.yaw
    forward = np.array([np.cos(angle), np.sin(angle)])
    right = np.array([np.sin(angle), -np.cos(angle)])
    xc = (np.arange(camera.width) - camera.cx) / camera.fx
    ray = forward[None, :] + xc[:, None] * right[None, :]
    norm = np.hypot(ray[:, 0], ray[:, 1])
    direction = ray / norm[:, None]  # (w, 2) unit, horizontal
    yc = (np.arange(camera.height) - camera.cy) / camera.fy
    slope = -yc[:, None] / norm[None, :]  # (h, w) height gained per horizontal metre
    columns = np.arange(camera.width)

    full = (scene.lo[:, 2] <= 0.0) & (scene.hi[:, 2] >= scene.ceiling)
    walls = np.flatnonzero(full)
    w_near, _, w_xface = _slabs(scene, walls, origin, direction)
    nearest = w_near.argmin(axis=1)
    t_wall = w_near[columns, nearest]

    with np.errstate(divide="ignore"):
        t_plane = np.where(slope < 0, height / -slope, (scene.ceiling - height) / slope)
    t = np.where(t_wall[None, :] < t_plane, t_wall[None, :], t_plane)
    box = np.where(t_wall[None, :] < t_plane, walls[nearest][None, :], -1)
    face = np.where(
        t_wall[None, :] < t_plane,
        np.where(w_xface[columns, nearest], F_X, F_Y)[None, :],
        np.where(slope < 0, F_FLOOR, F_CEILING),
    )

    others = np.flatnonzero(~full)
    if others.size:
        o_near, o_far, o_xface = _slabs(scene, others, origin, direction)
        o_near = np.where(o_near < t_wall[:, None], o_near, np.inf)
        order = np.argsort(o_near, axis=1, kind="stable")
        depth = int(np.isfinite(o_near).sum(axis=1).max())
        for k in range(depth):
            # Only the columns whose ray meets a k-th such box take part.
            cols = np.flatnonzero(np.isfinite(o_near[columns, order[:, k]]))
            pick = order[cols, k]
            tn = o_near[cols, pick][None, :]
            tf = o_far[cols, pick][None, :]
            b = others[pick]
            z0 = scene.lo[b, 2][None, :]
            z1 = scene.hi[b, 2][None, :]
            s = slope[:, cols]
            zn = height + s * tn
            zf = height + s * tf
            with np.errstate(divide="ignore", invalid="ignore"):
                t_top = (z1 - height) / s
                t_bottom = (z0 - height) / s
            side = (zn >= z0) & (zn <= z1)
            top = ~side & (zn > z1) & (zf <= z1) & (s < 0)
            bottom = ~side & (zn < z0) & (zf >= z0) & (s > 0)
            hit_t = np.where(side, tn, np.where(top, t_top, np.where(bottom, t_bottom, np.inf)))
            better = hit_t < t[:, cols]
            t[:, cols] = np.where(better, hit_t, t[:, cols])
            box[:, cols] = np.where(better, b[None, :], box[:, cols])
            side_face = np.where(o_xface[cols, pick], F_X, F_Y)[None, :]
            hit_face = np.where(side, side_face, np.where(top, F_TOP, F_BOTTOM))
            face[:, cols] = np.where(better, hit_face, face[:, cols])

    return Hits(t, box, face, origin, direction, slope, height)


# Per material: (colour, alternate) rows of one table, so shading is a single gather.
_COLOURS = np.array(
    [c for m in MATERIAL_NAMES for c in (MATERIALS[m].colour, MATERIALS[m].alternate)],
    dtype=np.float64,
)
_CELLS = np.array([MATERIALS[m].cell for m in MATERIAL_NAMES])
_LIGHT = np.array([1.0, 1.0, SHADE["x"], SHADE["y"], SHADE["top"], SHADE["bottom"]])
_PRINTED = np.array([MATERIALS[m].printed for m in MATERIAL_NAMES])
_FLAT_MATERIAL = np.array([MATERIAL_NAMES.index(FLOOR), MATERIAL_NAMES.index(CEILING)])


def shade(scene: Scene, hits: Hits) -> npt.NDArray[np.uint8]:
    """The colour image (height, width, 3) BGR: each surface's checker texture, modulated by
    the noise tile, its face's light and its distance."""
    t, face = hits.t, hits.face
    px = hits.origin[0] + hits.direction[None, :, 0] * t
    py = hits.origin[1] + hits.direction[None, :, 1] * t
    # Texture coordinates on the surface hit: along the face and up, or x and y on flats.
    vertical = (face == F_X) | (face == F_Y)
    u = np.where(face == F_X, py, px)
    v = np.where(vertical, hits.height + hits.slope * t, py)
    material = np.where(
        hits.box >= 0,
        scene.material[np.maximum(hits.box, 0)],
        _FLAT_MATERIAL[np.minimum(face, F_CEILING)],
    )
    cell = _CELLS[material]
    checker = (np.floor(u / cell) + np.floor(v / cell)).astype(np.int64) & 1
    colour = _COLOURS[2 * material + checker]
    printed = _PRINTED[material]
    if printed.any():
        m = material[printed]
        across = _across(scene, hits, printed, px[printed], py[printed], u[printed])
        share = np.clip(0.5 + PRINT_GAIN * _print(scene.prints, m, across, v[printed]), 0, 1)
        light, dark = _COLOURS[2 * m], _COLOURS[2 * m + 1]
        colour[printed] = dark + share[:, None] * (light - dark)
    tu = np.floor(u * NOISE_TEXELS_PER_METRE).astype(np.int64) % NOISE_SIZE
    tv = np.floor(v * NOISE_TEXELS_PER_METRE).astype(np.int64) % NOISE_SIZE
    factor = scene.noise[tu, tv] * _LIGHT[face] / (1.0 + DISTANCE_FADE * t)
    return np.clip(np.floor(colour * factor[:, :, None] + 0.5), 0, 255).astype(np.uint8)


def _across(
    scene: Scene, hits: Hits, where: npt.NDArray[np.bool_], px: Array, py: Array, u: Array
) -> Array:
    """The print's horizontal coordinate on the pixels `where`: on a side, metres from the
    side's left edge as seen from outside, so every side of a box shows the same print the
    same way round (a crate's label on each side, a pillar's marking on every face); on tops
    and bottoms, `u` unchanged."""
    box = np.maximum(hits.box[where], 0)
    face = hits.face[where]
    columns = np.broadcast_to(np.arange(hits.direction.shape[0]), hits.t.shape)[where]
    heading = hits.direction[columns]
    lo, hi = scene.lo[box], scene.hi[box]
    # Looking along +x the right hand points to -y; along +y, to +x (and so on round).
    along_x = np.where(heading[:, 0] > 0, hi[:, 1] - py, py - lo[:, 1])
    along_y = np.where(heading[:, 1] > 0, px - lo[:, 0], hi[:, 0] - px)
    return np.where(face == F_X, along_x, np.where(face == F_Y, along_y, u))


def _print(prints: Array, material: npt.NDArray[np.int64], u: Array, v: Array) -> Array:
    """Value noise of each point's material lattices at surface coordinates (u, v) metres:
    each octave bilinear between lattice values with a smoothstep, so the print has no seams
    or blocks."""
    total = np.zeros(u.shape)
    for octave, (frequency, weight) in enumerate(
        zip(PRINT_FREQUENCIES, PRINT_WEIGHTS, strict=True)
    ):
        x, y = u * frequency, v * frequency
        x0, y0 = np.floor(x), np.floor(y)
        fx, fy = x - x0, y - y0
        fx, fy = fx * fx * (3.0 - 2.0 * fx), fy * fy * (3.0 - 2.0 * fy)
        i0 = x0.astype(np.int64) % PRINT_LATTICE
        j0 = y0.astype(np.int64) % PRINT_LATTICE
        i1, j1 = (i0 + 1) % PRINT_LATTICE, (j0 + 1) % PRINT_LATTICE
        grid = prints[:, octave]
        a, b = grid[material, i0, j0], grid[material, i1, j0]
        c, d = grid[material, i0, j1], grid[material, i1, j1]
        top, bottom = a + fx * (b - a), c + fx * (d - c)
        total += weight * (top + fy * (bottom - top))
    return total


def bounding_box(
    landmarks: npt.NDArray[np.int16], landmark: int
) -> tuple[int, int, int, int] | None:
    """[x, y, w, h] in pixels of every pixel of the object buffer showing `landmark`, or
    None when none does."""
    rows, cols = np.nonzero(landmarks == landmark)
    if rows.size == 0:
        return None
    x0, x1 = int(cols.min()), int(cols.max())
    y0, y1 = int(rows.min()), int(rows.max())
    return x0, y0, x1 - x0 + 1, y1 - y0 + 1
