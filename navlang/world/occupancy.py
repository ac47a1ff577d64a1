"""ROS map_server / Nav2 occupancy maps: the YAML, the image, and world <-> cell transforms.

Cell values follow Nav2's map_io: with shade s in [0, 1] (colour channel mean over the value
of white, which is a PNM file's own maxval (`navlang.world.pnm`) and else the image type's
largest value; in trinary mode an alpha channel is averaged in as a fourth) and
p = 1 - s (p = s with `negate: 1`): trinary gives 100 where p > occupied_thresh, 0 where
p < free_thresh, else -1; scale gives the same ends and rint(100 (p - free) / (occ - free))
between them (transparent pixels -1); raw gives round(255 s) where that is 0..100, else -1.
Grid row 0 is the bottom row of the image, so cell (0, 0) is the lower-left pixel, whose
lower-left corner sits at `origin` (x, y), rotated by the origin yaw.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from navlang.diagnostics import Diagnostic, DiagnosticError, Sink, error, suggestion_help, warning
from navlang.files import what_is
from navlang.source import SourceFile, Span
from navlang.textlimits import quoted
from navlang.world.files import IMAGE_LIMIT, display_name, file_stamp, read_bytes, read_text
from navlang.world.imagecodec import decode
from navlang.world.imagesize import declared_size
from navlang.world.model import OccupancyMap
from navlang.world.pnm import decode_pnm
from navlang.world.ranges import MAX_COORDINATE, MIN_RESOLUTION

MAX_SIDE = 20_000
REQUIRED = ("image", "resolution", "origin")
OPTIONAL = ("negate", "occupied_thresh", "free_thresh", "mode")
MODES = ("trinary", "scale", "raw")
HEADER_BYTES = 1 << 18


def load_map(path: Path) -> OccupancyMap:
    """Read a map YAML and its image. Raises `DiagnosticError` naming file and line."""
    display = display_name(path)
    source = SourceFile(display, read_text(path, display))
    reader = _YamlReader(source)
    settings = reader.settings()
    image_path = _image_path(path, settings["image"])
    image_stamp = file_stamp(image_path)
    grid = _grid(image_path, settings, reader.where("image"), path.parent)
    return OccupancyMap(
        source=path,
        image=image_path,
        resolution=settings["resolution"],
        origin=settings["origin"],
        grid=grid,
        negate=settings["negate"],
        occupied_thresh=settings["occupied_thresh"],
        free_thresh=settings["free_thresh"],
        mode=settings["mode"],
        warnings=tuple(reader.warnings),
        image_stamp=image_stamp,
    )


def _image_path(yaml_path: Path, name: str) -> Path:
    image = Path(name)
    return image if image.is_absolute() else yaml_path.parent / image


class _YamlReader:
    def __init__(self, source: SourceFile) -> None:
        self.source = source
        self.sink = Sink()
        self.warnings: list[Diagnostic] = []
        self.document: Any = None

    def where(self, key: str) -> Span | None:
        doc: Any = self.document
        if not isinstance(doc, dict) or key not in doc:
            return None
        line0, col0 = self.document.lc.value(key)
        return _line_span(self.source, line0 + 1, col0)

    def _key(self, key: str) -> Span:
        line0, col0 = self.document.lc.key(key)
        return _line_span(self.source, line0 + 1, col0, len(str(key)))

    def _bad(self, key: str, message: str, label: str = "") -> None:
        span = self.where(key)
        if span is None:
            self.sink.add(error("E322", message, file=self.source.name))
        else:
            self.sink.add(error("E322", message, span, label))

    def settings(self) -> dict[str, Any]:
        from ruamel.yaml.error import YAMLError

        from navlang.world.landmarks import round_trip_yaml
        from navlang.world.yaml_bounds import yaml_problem

        try:
            self.document = round_trip_yaml().load(self.source.text)
        except YAMLError as exc:
            found = yaml_problem(exc, self.source.text)
            message = f"map YAML is not valid: {found.problem}"
            if found.line is None:
                raise DiagnosticError([error("E320", message, file=self.source.name)]) from None
            span = _line_span(self.source, found.line + 1, found.column, 1)
            raise DiagnosticError([error("E320", message, span)]) from None
        doc = self.document
        if not isinstance(doc, dict):
            raise DiagnosticError(
                [
                    error(
                        "E320",
                        "map YAML must be a mapping of keys to values",
                        file=self.source.name,
                    )
                ]
            )
        for key in REQUIRED:
            if doc.get(key) is None:  # `resolution:` with no value is as missing as no key
                self.sink.add(
                    error(
                        "E321",
                        f"map YAML has no `{key}`",
                        file=self.source.name,
                        help="a ROS map YAML needs `image`, `resolution` and `origin`",
                    )
                )
        for key in doc:
            if key not in REQUIRED + OPTIONAL:
                self.warnings.append(
                    warning(
                        "W320",
                        f"unknown key `{key}` in the map YAML is ignored",
                        self._key(key),
                        "not a map_server key",
                        help=suggestion_help(str(key), REQUIRED + OPTIONAL),
                    )
                )
        out: dict[str, Any] = {
            "image": self._image(doc.get("image")),
            "resolution": self._resolution(doc.get("resolution")),
            "origin": self._origin(doc.get("origin")),
            "negate": self._negate(doc.get("negate", 0)),
            "mode": self._mode(doc.get("mode", "trinary")),
        }
        occupied = self._threshold("occupied_thresh", doc.get("occupied_thresh", 0.65))
        free = self._threshold("free_thresh", doc.get("free_thresh", 0.196))
        if occupied is not None and free is not None and free > occupied:
            self._bad(
                "free_thresh",
                f"`free_thresh` ({free:g}) is above `occupied_thresh` ({occupied:g})",
                "must not exceed `occupied_thresh`",
            )
        out["occupied_thresh"] = occupied if occupied is not None else 0.65
        out["free_thresh"] = free if free is not None else 0.196
        if self.sink.has_errors:
            # the warnings (e.g. a misspelt key) often explain the errors
            raise DiagnosticError([*self.sink.sorted(), *self.warnings])
        return out

    def _image(self, value: Any) -> str:
        if value is not None and (not isinstance(value, str) or not value.strip()):
            self._bad("image", "`image` must be a file name", f"found {_kind(value)}")
        return str(value or "")

    def _resolution(self, value: Any) -> float:
        if value is None:
            return 0.0
        if not _is_number(value) or not math.isfinite(value):
            self._bad(
                "resolution",
                "`resolution` must be a number (metres per pixel)",
                f"found {_kind(value, number=True)}",
            )
            return 0.0
        if value <= 0:
            self._bad(
                "resolution", f"`resolution` must be positive, not {value:g}", "metres per pixel"
            )
        elif value < MIN_RESOLUTION:
            # finer cells would take grid coordinates past float64's range
            self._bad(
                "resolution",
                f"`resolution` must be at least {MIN_RESOLUTION:g} m per pixel, not {value:g}",
                "metres per pixel",
            )
        return float(value)

    def _origin(self, value: Any) -> tuple[float, float, float]:
        if value is None:
            return (0.0, 0.0, 0.0)
        ok = (
            isinstance(value, list)
            and len(value) == 3
            and all(_is_number(x) and math.isfinite(x) for x in value)
        )
        if not ok:
            self._bad(
                "origin",
                "`origin` must be `[x, y, yaw]` (3 finite numbers)",
                f"found {_kind(value, number=True)}",
            )
            return (0.0, 0.0, 0.0)
        if not all(abs(x) <= MAX_COORDINATE for x in value[:2]):
            self._bad(
                "origin",
                f"`origin` x and y must be at most {MAX_COORDINATE:g} m from 0",
                "too far",
            )
            return (0.0, 0.0, 0.0)
        if value[2] != 0:
            self.warnings.append(
                warning(
                    "W321",
                    f"the map's origin turns it by a yaw of {value[2]:g} rad, which Nav2's "
                    "costmap and AMCL ignore",
                    self.where("origin"),
                    "yaw is not 0",
                    notes=[
                        "navlang turns the map by it, as the OccupancyGrid message and RViz do; "
                        "Nav2 plans on the map unturned (navigation2 issue 1511)"
                    ],
                    help="rotate the image and write a yaw of 0, so that every tool reads the "
                    "map the same way",
                )
            )
        return (float(value[0]), float(value[1]), float(value[2]))

    def _negate(self, value: Any) -> bool:
        if value in (0, 1) and not isinstance(value, float):
            return bool(value)
        self._bad("negate", "`negate` must be 0 or 1", f"found {_kind(value, number=True)}")
        return False

    def _threshold(self, key: str, value: Any) -> float | None:
        if not _is_number(value) or not 0.0 <= value <= 1.0:
            self._bad(
                key, f"`{key}` must be a number from 0 to 1", f"found {_kind(value, number=True)}"
            )
            return None
        return float(value)

    def _mode(self, value: Any) -> str:
        if value in MODES:
            return str(value)
        self._bad("mode", "`mode` must be `trinary`, `scale` or `raw`", f"found {_kind(value)}")
        return "trinary"


def _line_span(source: SourceFile, line: int, column0: int, length: int = 0) -> Span:
    line = max(1, min(line, source.line_count))
    text = source.line_text(line)
    if not length:
        value = text[column0:]
        cut = value.find(" #")
        length = len((value[:cut] if cut >= 0 else value).rstrip())
    start = source.line_starts[line - 1] + min(column0, len(text))
    return source.span(start, start + max(1, length))


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _kind(value: Any, *, number: bool = False) -> str:
    """`value` as "found ..." shows it. Where a number belongs (`number`), text is called text:
    a quoted `"0.2"` shown as `0.2` would contradict the message."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, float) and value.is_integer():
        return f"`{value!r}`"  # `negate: 0.0` is not `0`
    if _is_number(value):
        return f"`{value:g}`"
    if isinstance(value, str):
        return f'the text "{quoted(value)}"' if number else f"`{quoted(value)}`"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if value is None:
        return "nothing"
    return "a mapping" if isinstance(value, dict) else f"a {type(value).__name__}"


def _grid(
    image: Path, settings: dict[str, Any], where: Span | None, folder: Path
) -> NDArray[np.int8]:
    shown = display_name(image)

    def fail(message: str, code: str = "E323", **extra: Any) -> DiagnosticError:
        if where is None:
            return DiagnosticError([error(code, message, file=shown, **extra)])
        return DiagnosticError([error(code, message, where, **extra)])

    found = what_is(image)
    if found is None:
        help = None
        if image.is_absolute() and (folder / image.name).is_file():
            help = (
                "`image` is an absolute path; a file of that name is beside the YAML: "
                f"`image: {image.name}`"
            )
        raise fail(f"map image `{shown}` does not exist", help=help)
    if found != "a regular file":
        raise fail(f"map image `{shown}` is {found}, not a regular file")
    try:
        data = read_bytes(image, shown, IMAGE_LIMIT)
    except DiagnosticError as exc:
        raise fail(exc.diagnostics[0].message) from None
    size = declared_size(data[:HEADER_BYTES])
    if size is not None and (size[0] > MAX_SIDE or size[1] > MAX_SIDE):
        raise fail(
            f"map image `{shown}` declares {size[0]} x {size[1]} pixels, more than the "
            f"{MAX_SIDE} x {MAX_SIDE} limit",
            code="E324",
        )
    # A PNM file's own maxval is its white (map_server and Nav2 scale by it); OpenCV does not.
    pnm = decode_pnm(data)
    pixels, white = pnm if pnm is not None else (decode(data), None)
    if pixels is None or pixels.size == 0:
        raise fail(f"map image `{shown}` cannot be decoded (corrupt or not an image)")
    if max(pixels.shape[:2]) > MAX_SIDE:
        raise fail(
            f"map image `{shown}` has {pixels.shape[1]} x {pixels.shape[0]} pixels, more than "
            f"the {MAX_SIDE} x {MAX_SIDE} limit",
            code="E324",
        )
    return occupancy_values(
        pixels,
        settings["mode"],
        settings["negate"],
        settings["occupied_thresh"],
        settings["free_thresh"],
        white,
    )


def occupancy_values(
    pixels: NDArray[Any],
    mode: str,
    negate: bool,
    occupied: float,
    free: float,
    white: float | None = None,
) -> NDArray[np.int8]:
    """Occupancy values of a decoded image (OpenCV layout: rows top-down, BGR[A]), bottom row
    first. `white` is the value of a white pixel: the image type's largest unless the file
    says otherwise (a PNM file's maxval)."""
    if white is not None:
        full = float(white)
    else:
        full = float(np.iinfo(pixels.dtype).max) if pixels.dtype.kind in "ui" else 1.0
    alpha = None
    if pixels.ndim == 3:
        if pixels.shape[2] in (2, 4):
            alpha = pixels[:, :, -1]
            pixels = pixels[:, :, :-1]
        shade = pixels.astype(np.float64).mean(axis=2) / full
    else:
        shade = pixels.astype(np.float64) / full
    if mode == "trinary" and alpha is not None:
        # Nav2's map_io (and ROS 1 map_server) average the alpha in with the three colour
        # channels in trinary mode (a grey pixel's three are equal), so a transparent pixel
        # counts darker.
        shade = (3.0 * shade + alpha.astype(np.float64) / full) / 4.0
    if mode == "raw":
        # std::round, as map_io: halves away from zero (a maxval-100 PGM has halves)
        value = np.floor(shade * 255.0 + 0.5)
        grid = np.where((value >= 0) & (value <= 100), value, -1)
    else:
        p = shade if negate else 1.0 - shade
        between: NDArray[Any]
        if mode == "scale":
            span = occupied - free
            between = np.rint((p - free) / span * 100.0) if span > 0 else np.full(p.shape, 100.0)
        else:
            between = np.full(p.shape, -1.0)
        grid = np.where(p > occupied, 100.0, np.where(p < free, 0.0, between))
        if mode == "scale" and alpha is not None:
            # Nav2: a pixel that is not fully opaque is unknown in scale mode
            grid = np.where(alpha < np.iinfo(alpha.dtype).max, -1.0, grid)
    return np.ascontiguousarray(np.flipud(grid).astype(np.int8))


# --- transforms ---------------------------------------------------------------------------


def _rotation(yaw: float) -> NDArray[np.float64]:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def world_to_cell(grid_map: OccupancyMap, xy: NDArray[Any]) -> NDArray[np.int64]:
    """(n, 2) frame coordinates -> (n, 2) int64 (row, col) of the cell holding each point,
    row 0 at the bottom. Points off the map give rows/cols outside the grid."""
    x0, y0, yaw = grid_map.origin
    local = (np.asarray(xy, dtype=np.float64).reshape(-1, 2) - (x0, y0)) @ _rotation(yaw)
    cols = np.floor(local[:, 0] / grid_map.resolution)
    rows = np.floor(local[:, 1] / grid_map.resolution)
    return np.column_stack((rows, cols)).astype(np.int64)


def cell_to_world(
    grid_map: OccupancyMap, rows: NDArray[Any], cols: NDArray[Any]
) -> NDArray[np.float64]:
    """Frame coordinates (n, 2) of the centres of cells (row, col)."""
    x0, y0, yaw = grid_map.origin
    local = np.column_stack(
        (
            (np.asarray(cols, dtype=np.float64).ravel() + 0.5) * grid_map.resolution,
            (np.asarray(rows, dtype=np.float64).ravel() + 0.5) * grid_map.resolution,
        )
    )
    return local @ _rotation(yaw).T + (x0, y0)


def inside(grid_map: OccupancyMap, cells: NDArray[Any]) -> NDArray[np.bool_]:
    """Which (row, col) pairs lie on the grid."""
    rows, cols = grid_map.grid.shape
    c = np.asarray(cells).reshape(-1, 2)
    return (c[:, 0] >= 0) & (c[:, 0] < rows) & (c[:, 1] >= 0) & (c[:, 1] < cols)
