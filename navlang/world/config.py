"""`world.toml`: discovery, keys and their checks.

tomllib keeps no positions, so the keys are located in the text by a small line scanner; it
only has to find `[table]` headers and `key =` lines, which is all `world.toml` uses.
No numpy here: `navlang check` reads the config.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from navlang.diagnostics import Diagnostic, DiagnosticError, Sink, error, suggestion_help
from navlang.files import what_is
from navlang.names import normal_name
from navlang.source import SourceFile, Span
from navlang.textlimits import limit_error
from navlang.world.files import CONFIG_LIMIT, display_name, read_text
from navlang.world.ranges import MAX_COORDINATE
from navlang.world.settings import ActionSpec, RoadmapParams, RobotParams, TurnParams, WorldConfig

POSEGRAPH_FORMATS = ("auto", "g2o", "tum", "kitti", "navlang-json")
UP_AXES = ("z", "-z", "y", "-y", "x", "-x")

# Keys per table; the value says whether the key names a file ("file"), a folder ("dir").
WORLD_KEYS = (
    "posegraph",
    "posegraph_format",
    "map",
    "landmarks",
    "rig",
    "keyframes",
    "keyframes_are_panoramas",
    "up",
    "map_from_world",
    "frame",
)
ROADMAP_KEYS = (
    "k",
    "radius",
    "collision_check",
    "robot_radius",
    "unknown_is_obstacle",
    "drop_pose_edges_through_obstacles",
)
TURN_KEYS = ("min_angle", "max_angle")
ROBOT_KEYS = ("speed", "turn_rate")
ACTION_KEYS = ("duration", "rmf_category", "description")
# `[actions]` holds one table per action, named by the user: its keys are checked per action.
TABLES = {
    "world": WORLD_KEYS,
    "roadmap": ROADMAP_KEYS,
    "turns": TURN_KEYS,
    "robot": ROBOT_KEYS,
    "actions": (),
}


@dataclass(frozen=True)
class _Place:
    key: Span
    value: Span


class _Locator:
    """Where each `table.key` sits in the text (key and value spans)."""

    # A dotted key whose parts are bare or "quoted" (`[actions."open door"]`).
    _PART = r'(?:[A-Za-z0-9_\-]+|"(?:[^"\\]|\\.)*")'
    _DOTTED = rf"{_PART}(?:\s*\.\s*{_PART})*"
    _HEADER = re.compile(rf"\s*\[\s*({_DOTTED})\s*\]\s*(#.*)?$")
    _KEY = re.compile(rf"\s*({_DOTTED})\s*=\s*")

    def __init__(self, source: SourceFile) -> None:
        self.source = source
        self.places: dict[tuple[str, ...], _Place] = {}
        self.tables: dict[str, Span] = {}
        table: tuple[str, ...] = ()
        depth = 0
        for number in range(1, source.line_count + 1):
            text = source.line_text(number)
            start = source.line_starts[number - 1]
            if depth > 0:
                depth = max(0, depth + _bracket_balance(text))
                continue
            header = self._HEADER.match(text)
            if header:
                table = _key_parts(header.group(1))
                self.tables.setdefault(".".join(table), self._span(start, header.span(1)))
                continue
            key = self._KEY.match(text)
            if not key:
                continue
            path = table + _key_parts(key.group(1))
            value_text = _strip_comment(text[key.end() :])
            value = (start + key.end(), start + key.end() + max(1, len(value_text)))
            self.places.setdefault(
                path, _Place(self._span(start, key.span(1)), source.span(*value))
            )
            depth = max(0, _bracket_balance(text[key.end() :]))

    def _span(self, line_start: int, cols: tuple[int, int]) -> Span:
        return self.source.span(line_start + cols[0], line_start + cols[1])

    def key(self, path: tuple[str, ...]) -> Span | None:
        place = self.places.get(path)
        if place:
            return place.key
        return self.tables.get(".".join(path))

    def value(self, path: tuple[str, ...]) -> Span | None:
        place = self.places.get(path)
        return place.value if place else self.key(path)


def _bare_or_quoted(key: str) -> str:
    """A TOML key part as it must be written: bare when it can be, else quoted."""
    return key if re.fullmatch(r"[A-Za-z0-9_\-]+", key) else json.dumps(key, ensure_ascii=False)


_KEY_PART = re.compile(r'\s*([A-Za-z0-9_\-]+|"(?:[^"\\]|\\.)*")\s*(?:\.|$)')


def _key_parts(dotted: str) -> tuple[str, ...]:
    """The parts of a dotted TOML key as tomllib names them (quotes removed, escapes read)."""
    parts = []
    for match in _KEY_PART.finditer(dotted):
        part = match.group(1)
        if part.startswith('"'):
            try:
                part = json.loads(part)
            except ValueError:  # a TOML escape JSON lacks: keep the text, only spans suffer
                part = part[1:-1]
        parts.append(part)
    return tuple(parts)


def _strip_comment(text: str) -> str:
    quote = ""
    for index, char in enumerate(text):
        if quote:
            if char == quote:
                quote = ""
        elif char in "\"'":
            quote = char
        elif char == "#":
            return text[:index].rstrip()
    return text.rstrip()


def _bracket_balance(text: str) -> int:
    text = _strip_comment(text)
    quote = ""
    balance = 0
    for char in text:
        if quote:
            if char == quote:
                quote = ""
        elif char in "\"'":
            quote = char
        elif char in "[{":
            balance += 1
        elif char in "]}":
            balance -= 1
    return balance


_TOML_POSITION = re.compile(r"\(at line (\d+), column (\d+)\)")


def load_config(path: Path, *, new_landmark_file: bool = False) -> WorldConfig:
    """Read and check `world.toml`; paths inside are joined to its folder. Raises
    `DiagnosticError` with every problem found. With `new_landmark_file` a landmark file that
    does not exist yet is no problem (`navlang landmark add` creates it)."""
    display = display_name(path)
    text = read_text(path, display, CONFIG_LIMIT)
    source = SourceFile(display, text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DiagnosticError([_syntax_error(source, exc)]) from None
    except (RecursionError, ValueError) as exc:
        # tomllib nests a Python call per `[` or `{`, and int() refuses over 4300 digits.
        help = "no setting of a world needs this; is the file damaged?"
        raise limit_error("E301", "`world.toml`", source, exc, help) from None
    checker = _Checker(path, source, _Locator(source), data)
    checker.may_be_missing = {"landmarks"} if new_landmark_file else set()
    return checker.config()


def _syntax_error(source: SourceFile, exc: tomllib.TOMLDecodeError) -> Diagnostic:
    message = str(exc)
    found = _TOML_POSITION.search(message)
    reason = _TOML_POSITION.sub("", message).strip().rstrip(".")
    reason = reason[:1].lower() + reason[1:]
    # By its own name: `--world site.toml` (or a file named by mistake) is not `world.toml`.
    message = f"`{Path(source.name).name}` is not valid TOML: {reason}"
    if not found:
        return error("E301", message, file=source.name)
    line, column = int(found.group(1)), int(found.group(2))
    line = min(line, source.line_count)
    offset = source.line_starts[line - 1] + column - 1
    return error("E301", message, source.span(offset, offset + 1))


class _Checker:
    def __init__(
        self, path: Path, source: SourceFile, where: _Locator, data: dict[str, Any]
    ) -> None:
        self.path = path
        self.source = source
        self.where = where
        self.data = data
        self.sink = Sink()
        self.may_be_missing: set[str] = set()

    # --- diagnostics ---

    def _problem(
        self,
        code: str,
        message: str,
        path: tuple[str, ...],
        label: str = "",
        *,
        on_value: bool = True,
        help: str | None = None,
    ) -> None:
        span = self.where.value(path) if on_value else self.where.key(path)
        if span is None:
            self.sink.add(error(code, message, help=help, file=self.source.name))
        else:
            self.sink.add(error(code, message, span, label, help=help))

    def _unknown_keys(self) -> None:
        for name in sorted(self.data):
            value = self.data[name]
            if name not in TABLES:
                self._problem(
                    "E302",
                    f"unknown table `[{name}]` in `world.toml`",
                    (name,),
                    "not a table navlang knows",
                    on_value=False,
                    help=suggestion_help(name, TABLES),
                )
                continue
            if not isinstance(value, dict):
                self._problem("E303", f"`{name}` must be a table", (name,), "expected `[...]`")
                continue
            if name == "actions":
                continue  # `_actions` checks each action's table
            for key in sorted(value):
                if key not in TABLES[name]:
                    self._problem(
                        "E302",
                        f"unknown key `{key}` in `[{name}]`",
                        (name, key),
                        "not a key of this table",
                        on_value=False,
                        help=suggestion_help(key, TABLES[name]),
                    )

    def _get(self, table: str, key: str, default: Any, check: Callable[[Any], str | None]) -> Any:
        return self._get_in((table,), key, default, check)

    def _file(self, key: str, *, folder: bool = False) -> Path | None:
        name = self._get("world", key, None, _text)
        if name is None:
            return None
        joined = self.path.parent / name
        found = what_is(joined)
        wanted = "a folder" if folder else "a regular file"
        if found is None and key in self.may_be_missing:
            return joined
        if found != wanted:
            what = "folder" if folder else "file"
            self._problem(
                "E305",
                f"{what} `{name}` named by `world.{key}` "
                + ("does not exist" if found is None else f"is {found}, not {wanted}"),
                ("world", key),
                f"no such {what}" if found is None else f"not {wanted}",
                help=f"paths are relative to the folder of `{self.source.name}`",
            )
        return joined

    # --- the config ---

    def config(self) -> WorldConfig:
        self._unknown_keys()
        world = self.data.get("world")
        posegraph = self._file("posegraph")
        if posegraph is None and not (isinstance(world, dict) and "posegraph" in world):
            where = self.where.key(("world",))
            message = "`world.toml` has no `posegraph`"
            help = 'add `posegraph = "FILE"` under `[world]`'
            if where:
                self.sink.add(error("E304", message, where, "in this table", help=help))
            else:
                self.sink.add(error("E304", message, help=help, file=self.source.name))
        options = {
            "posegraph_format": self._get(
                "world", "posegraph_format", "auto", _choice(POSEGRAPH_FORMATS)
            ),
            "map": self._file("map"),
            "landmarks": self._file("landmarks"),
            "rig": self._file("rig"),
            "keyframes": self._file("keyframes", folder=True),
            "keyframes_are_panoramas": self._get(
                "world", "keyframes_are_panoramas", False, _boolean
            ),
            "up": self._get("world", "up", "z", _choice(UP_AXES)),
            "map_from_world": _as_matrix(self._get("world", "map_from_world", None, _matrix4)),
            "frame": self._get("world", "frame", "map", _frame_name),
        }
        defaults = RoadmapParams()
        roadmap = RoadmapParams(
            k=self._get("roadmap", "k", defaults.k, _neighbour_count),
            radius=float(self._get("roadmap", "radius", defaults.radius, _positive_number)),
            collision_check=self._get(
                "roadmap", "collision_check", defaults.collision_check, _boolean
            ),
            robot_radius=float(
                self._get("roadmap", "robot_radius", defaults.robot_radius, _non_negative)
            ),
            unknown_is_obstacle=self._get(
                "roadmap", "unknown_is_obstacle", defaults.unknown_is_obstacle, _boolean
            ),
            drop_pose_edges_through_obstacles=self._get(
                "roadmap",
                "drop_pose_edges_through_obstacles",
                defaults.drop_pose_edges_through_obstacles,
                _boolean,
            ),
        )
        turns = self._turns()
        robot_defaults = RobotParams()
        robot = RobotParams(
            speed=float(self._get("robot", "speed", robot_defaults.speed, _positive_number)),
            turn_rate=float(
                self._get("robot", "turn_rate", robot_defaults.turn_rate, _positive_number)
            ),
        )
        actions = self._actions()
        self.sink.raise_if_errors()
        assert posegraph is not None
        if options["map_from_world"] is None:
            del options["map_from_world"]
        return WorldConfig(
            path=self.path,
            posegraph=posegraph,
            roadmap=roadmap,
            turns=turns,
            robot=robot,
            actions=actions,
            **options,
        )

    def _actions(self) -> tuple[ActionSpec, ...]:
        """`[actions.NAME]` tables in the file's order, names NFC-normalised."""
        section = self.data.get("actions")
        if not isinstance(section, dict):
            return ()
        found: dict[str, ActionSpec] = {}
        for name, table in section.items():
            path = ("actions", name)
            if not isinstance(table, dict):
                self._problem(
                    "E303",
                    f"action `{name}` must be a table",
                    path,
                    _found(table),
                    help=f"write `[actions.{_bare_or_quoted(name)}]` with `duration = SECONDS` "
                    "under it",
                )
                continue
            for key in sorted(table):
                if key not in ACTION_KEYS:
                    self._problem(
                        "E302",
                        f"unknown key `{key}` in `[actions.{_bare_or_quoted(name)}]`",
                        (*path, key),
                        "not a key of an action",
                        on_value=False,
                        help=suggestion_help(key, ACTION_KEYS),
                    )
            key = normal_name(name)
            if "duration" not in table:
                self._problem(
                    "E360",
                    f"action `{name}` has no `duration`",
                    path,
                    "declared here",
                    on_value=False,
                    help=f"add `duration = SECONDS` under `[actions.{_bare_or_quoted(name)}]`",
                )
                continue
            if key in found:
                self._problem(
                    "E361",
                    f"action `{name}` is declared twice (the names differ only in how their "
                    "letters are encoded)",
                    path,
                    "declared again here",
                    on_value=False,
                    help="keep one of the two declarations",
                )
                continue
            duration = self._get_in(path, "duration", 0.0, _non_negative)
            category = self._get_in(path, "rmf_category", None, _text)
            description = self._get_in(path, "description", None, _text)
            found[key] = ActionSpec(
                key, float(duration), category, description, self.where.key(path), written=name
            )
        return tuple(found.values())

    def _get_in(
        self, path: tuple[str, ...], key: str, default: Any, check: Callable[[Any], str | None]
    ) -> Any:
        """`_get` for a key of a nested table (`actions.photo.duration`)."""
        section: Any = self.data
        for part in path:
            section = section.get(part) if isinstance(section, dict) else None
        if not isinstance(section, dict) or key not in section:
            return default
        value = section[key]
        # A hexadecimal literal escapes int()'s digit limit; no setting needs 64 bits.
        problem = "is too large" if _huge(value) else check(value)
        if problem:
            dotted = ".".join((*path, key))
            self._problem("E303", f"`{dotted}` {problem}", (*path, key), _found(value))
            return default
        return value

    def _turns(self) -> TurnParams:
        defaults = TurnParams()
        low = float(self._get("turns", "min_angle", defaults.min_angle, _angle))
        high = float(self._get("turns", "max_angle", defaults.max_angle, _angle))
        if low >= high:
            self._problem(
                "E303",
                f"`turns.min_angle` ({_shown(low)}) must be below `turns.max_angle` "
                f"({_shown(high)})",
                ("turns", "min_angle"),
                "not below `max_angle`",
            )
        return TurnParams(min_angle=low, max_angle=high)


# --- value checks: each returns what is wrong, or None ---


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and not _huge(value)


def _huge(value: Any) -> bool:
    """An integer past 64 bits: float() and str() of it may fail, and no setting needs it."""
    return isinstance(value, int) and abs(value) >= 2**63


def _shown(value: Any) -> str:
    if _huge(value):
        return "a number past 64 bits"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value)) if abs(value) < 1e15 else repr(value)
    return str(value)


def _found(value: Any) -> str:
    if isinstance(value, bool):
        return "found a boolean"
    if _is_number(value):
        return f"found `{_shown(value)}`"
    if isinstance(value, str):
        return "found a string"
    if isinstance(value, list):
        return "found a list"
    if isinstance(value, dict):
        return "found a table"
    return "found a date or time"


def _text(value: Any) -> str | None:
    if not isinstance(value, str):
        return "must be a string"
    return None if value.strip() else "must not be empty"


# A ROS frame id as tf2 and Nav2 write them; it is copied into output headers and comments,
# so a newline or `#` in it would break those files.
_FRAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_./-]*")


def _frame_name(value: Any) -> str | None:
    problem = _text(value)
    if problem is None and not _FRAME.fullmatch(value):
        return "must be a frame name: letters, digits, `_`, `.`, `/` and `-` (like `map`)"
    return problem


def _boolean(value: Any) -> str | None:
    return None if isinstance(value, bool) else "must be `true` or `false`"


def _choice(options: tuple[str, ...]) -> Callable[[Any], str | None]:
    def check(value: Any) -> str | None:
        if isinstance(value, str) and value in options:
            return None
        return "must be one of " + ", ".join(f'"{o}"' for o in options)

    return check


def _positive_int(value: Any) -> str | None:
    if not isinstance(value, int) or isinstance(value, bool):
        return "must be a whole number"
    return None if value >= 1 else "must be at least 1"


# k-NN rows are allocated n x k; far above any useful k, far below what would exhaust memory.
MAX_K = 1000


def _neighbour_count(value: Any) -> str | None:
    problem = _positive_int(value)
    if problem is None and value > MAX_K:
        return f"must be at most {MAX_K} (each node links to its k nearest neighbours)"
    return problem


def _positive_number(value: Any) -> str | None:
    if not _is_number(value) or not math.isfinite(value):
        return "must be a number"
    return None if value > 0 else "must be positive"


def _non_negative(value: Any) -> str | None:
    if not _is_number(value) or not math.isfinite(value):
        return "must be a number"
    return None if value >= 0 else "must not be negative"


def _angle(value: Any) -> str | None:
    if not _is_number(value) or not math.isfinite(value):
        return "must be a number of degrees"
    return None if 0 <= value <= 180 else "must be between 0 and 180 degrees"


def _matrix4(value: Any) -> str | None:
    rows_ok = (
        isinstance(value, list)
        and len(value) == 4
        and all(isinstance(row, list) and len(row) == 4 for row in value)
    )
    if not rows_ok:
        return "must be a 4x4 matrix (4 lists of 4 numbers)"
    if not all(_is_number(x) and math.isfinite(x) for row in value for x in row):
        return "must hold finite numbers only"
    if not all(abs(x) <= MAX_COORDINATE for row in value for x in row):
        return f"must hold numbers of at most {MAX_COORDINATE:g} in size"
    if [float(x) for x in value[3]] != [0.0, 0.0, 0.0, 1.0]:
        return "must have last row [0, 0, 0, 1]"
    return None


def _as_matrix(value: list[list[float]] | None) -> tuple[tuple[float, ...], ...] | None:
    if value is None:
        return None
    return tuple(tuple(float(x) for x in row) for row in value)


def value_span(path: Path, table: str, key: str) -> Span | None:
    """Where `table.key`'s value is written in `world.toml`, for later checks (E340)."""
    display = display_name(path)
    try:
        text = read_text(path, display)
    except DiagnosticError:
        return None
    return _Locator(SourceFile(display, text)).value((table, key))
