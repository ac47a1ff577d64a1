"""The studio's routes: what each API call does, over the workspace engine (programs, worlds)
and the panorama and landmark code the command line uses. No HTTP here beyond `Request` and
`Response`; `http.py` checks the Host and token before any of this runs."""

from __future__ import annotations

import hashlib
import re
import threading
from collections import OrderedDict
from importlib import resources
from pathlib import Path
from typing import Any

from navlang.diagnostics import Diagnostic, DiagnosticError
from navlang.files import ReadError, WriteError, read_regular, write_atomic
from navlang.lang.reader import MAX_BYTES as PROGRAM_BYTES
from navlang.report import diagnostic_json
from navlang.studio import looking, mapdata
from navlang.studio.http import ApiError, Request, Response
from navlang.studio.palette import statements
from navlang.studio.program import analysis_payload
from navlang.studio.security import inside
from navlang.workspace.engine import Workspace
from navlang.workspace.worlds import WorldState

STATIC_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".svg": "image/svg+xml",
    ".png": "image/png",
    ".txt": "text/plain; charset=utf-8",
}
IMAGE_TYPES = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}
MAX_PROGRAMS = 2000
# Programs kept open in the engine, the most recently edited: two tabs (or a switch while an
# analysis runs) each keep theirs, and a long session does not pile them up.
KEEP_DOCUMENTS = 4
MAX_READ = 64 * 2**20  # a thumbnail or a landmark file; programs have the front end's limit


def read_file(path: Path, what: str, limit: int = MAX_READ) -> bytes | None:
    """The bytes of a regular file, None when there is none; a FIFO, a device or a file over
    the limit is a 422, so no request can hang a server thread on it."""
    try:
        return read_regular(path, limit)
    except ReadError as exc:
        if exc.missing:
            return None
        raise ApiError(422, f"{what} {exc.reason}") from None


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def world_stamp(state: WorldState) -> str:
    """Names the version of the world's files (sizes and modification times)."""
    return digest(repr(state.stamp).encode("utf-8"))[:16]


def _diagnostics(items: tuple[Diagnostic, ...] | list[Diagnostic]) -> list[dict[str, object]]:
    return [diagnostic_json(d) for d in items]


def _refused(status: int, exc: DiagnosticError) -> ApiError:
    return ApiError(status, str(exc), diagnostics=_diagnostics(exc.diagnostics))


class Studio:
    """One world (its `world.toml`), the program the studio was started on (relative to the
    world's folder), and the engine every program goes through."""

    def __init__(self, world: Path, program: str | None, engine: Workspace, token: str) -> None:
        self.world = world.resolve()
        self.folder = self.world.parent
        self.program = program
        self.engine = engine
        self.token = token
        self.panoramas = looking.Panoramas()
        self._landmark_lock = threading.Lock()
        # A save reads the file, compares its hash and writes: one at a time, so two pages
        # that opened the same version cannot both write (the second gets the 409).
        self._save_lock = threading.Lock()
        self._documents_lock = threading.Lock()
        self._recent: OrderedDict[Path, None] = OrderedDict()
        self.routes: list[tuple[str, re.Pattern[str], Any]] = [
            ("GET", re.compile(r"/"), self.page),
            ("GET", re.compile(r"/static/(.+)"), self.static),
            ("GET", re.compile(r"/api/session"), self.session),
            ("GET", re.compile(r"/api/map"), self.map),
            ("GET", re.compile(r"/api/map\.png"), self.map_image),
            ("GET", re.compile(r"/api/keyframe/(-?\d{1,18})"), self.keyframe),
            ("GET", re.compile(r"/api/panorama/(-?\d{1,18})\.jpg"), self.panorama),
            ("GET", re.compile(r"/api/thumbnail/(.+)"), self.thumbnail),
            ("GET", re.compile(r"/api/file"), self.read_program),
            ("POST", re.compile(r"/api/analyse"), self.analyse),
            ("POST", re.compile(r"/api/save"), self.save),
            ("POST", re.compile(r"/api/landmarks"), self.add_landmark),
            ("POST", re.compile(r"/api/landmarks/rename"), self.rename_landmark),
            ("POST", re.compile(r"/api/landmarks/delete"), self.delete_landmark),
        ]

    def __call__(self, request: Request) -> Response:
        allowed = False
        for method, pattern, handler in self.routes:
            found = pattern.fullmatch(request.path)
            if found is None:
                continue
            allowed = True
            if method == request.method:
                response: Response = handler(request, *found.groups())
                return response
        raise ApiError(405 if allowed else 404, "no such page" if not allowed else "wrong method")

    # --- the page ---------------------------------------------------------------------------

    def page(self, request: Request) -> Response:
        html = _static_bytes("index.html").decode("utf-8").replace("{{token}}", self.token)
        return Response(200, html.encode("utf-8"), STATIC_TYPES[".html"])

    def static(self, request: Request, name: str) -> Response:
        suffix = Path(name).suffix.lower()
        if suffix not in STATIC_TYPES or not re.fullmatch(r"[A-Za-z0-9_-]+(\.[a-z]+)+", name):
            raise ApiError(404, "no such file")
        return Response(200, _static_bytes(name), STATIC_TYPES[suffix])

    # --- the world --------------------------------------------------------------------------

    def _state(self, *, loaded: bool) -> WorldState:
        state = self.engine.loaded_world(self.world) if loaded else self.engine.world_at(self.world)
        assert state is not None  # the engine was made with this world as its override
        return state

    def _loaded(self) -> WorldState:
        state = self._state(loaded=True)
        if state.world is None or state.roadmap is None or state.config is None:
            raise ApiError(
                422, "the world cannot be loaded", diagnostics=_diagnostics(state.diagnostics)
            )
        return state

    def session(self, request: Request) -> Response:
        state = self._state(loaded=False)
        return Response.of_json(
            {
                "world": self.world.relative_to(self.folder).as_posix(),
                "folder": self.folder.name,
                "program": self.program,
                "programs": self._programs(),
                "statements": statements(),
                "diagnostics": _diagnostics(state.diagnostics),
            }
        )

    def _programs(self) -> list[str]:
        found = []
        for path in sorted(self.folder.rglob("*.nav")):
            if inside(self.folder, path.relative_to(self.folder).as_posix()) is not None:
                found.append(path.relative_to(self.folder).as_posix())
            if len(found) >= MAX_PROGRAMS:
                break
        return found

    def map(self, request: Request) -> Response:
        state = self._loaded()
        assert state.world is not None and state.roadmap is not None and state.config is not None
        with_images = looking.keyframes_with_images(state.config)
        payload = mapdata.map_payload(state.world, state.roadmap, with_images)
        payload["diagnostics"] = _diagnostics(state.diagnostics)
        payload["stamp"] = world_stamp(state)
        return Response.of_json(payload)

    def map_image(self, request: Request) -> Response:
        state = self._loaded()
        assert state.world is not None
        data = mapdata.map_png(state.world)
        if data is None:
            raise ApiError(404, "the world has no occupancy map")
        return Response(200, data, "image/png")

    def keyframe(self, request: Request, text: str) -> Response:
        state = self._loaded()
        assert state.world is not None and state.roadmap is not None and state.config is not None
        node = int(text)
        if not state.roadmap.has_node(node):
            raise ApiError(404, f"keypose {node} is not a node of the roadmap")
        with_images = looking.keyframes_with_images(state.config)
        return Response.of_json(
            {
                "node": node,
                "images": node in with_images,
                "neighbours": looking.neighbours(state.world, state.roadmap, node, with_images),
                "landmarks": looking.seen_landmarks(state.config, state.world, node)
                if node in with_images
                else [],
            }
        )

    def panorama(self, request: Request, text: str) -> Response:
        state = self._loaded()
        assert state.config is not None
        try:
            data = self.panoramas.get(state.config, int(text))
        except DiagnosticError as exc:
            raise _refused(404, exc) from None
        return Response(200, data, "image/jpeg")

    def thumbnail(self, request: Request, name: str) -> Response:
        state = self._loaded()
        assert state.world is not None and state.config is not None
        mark = next((m for m in state.world.landmarks.values() if m.name == name), None)
        if mark is None or mark.thumbnail is None or state.config.landmarks is None:
            raise ApiError(404, f"landmark `{name}` has no thumbnail")
        base = state.config.landmarks.parent
        relative = (base.resolve() / mark.thumbnail).resolve()
        path = None
        if relative.is_relative_to(self.folder):
            path = inside(self.folder, relative.relative_to(self.folder).as_posix())
        suffix = Path(mark.thumbnail).suffix.lower()
        data = None if path is None or suffix not in IMAGE_TYPES else read_file(path, "the image")
        if data is None:
            raise ApiError(404, f"the thumbnail of `{name}` is not a file in the world folder")
        return Response(200, data, IMAGE_TYPES[suffix])

    # --- programs ---------------------------------------------------------------------------

    def _program_path(self, relative: object) -> Path:
        if not isinstance(relative, str) or not relative.endswith(".nav"):
            raise ApiError(400, "a program is a `.nav` path relative to the world's folder")
        path = inside(self.folder, relative)
        # The file the path leads to is a program too (not a `.nav` link to world.toml).
        if path is None or path.suffix != ".nav":
            raise ApiError(404, f"`{relative}` is not a program inside the world's folder")
        return path

    def read_program(self, request: Request) -> Response:
        path = self._program_path(request.query.get("path"))
        data = read_file(path, "the program", PROGRAM_BYTES)
        shown = request.query["path"]
        if data is None:
            return Response.of_json({"path": shown, "text": "", "hash": None, "bom": False})
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            raise ApiError(422, "the program is not UTF-8 text") from None
        # The text without its byte order mark (the page saves it back when `bom`).
        bom = text.startswith("\ufeff")
        return Response.of_json(
            {"path": shown, "text": text.removeprefix("\ufeff"), "hash": digest(data), "bom": bom}
        )

    def analyse(self, request: Request) -> Response:
        body = request.json()
        path = self._program_path(body.get("path"))
        text, version = body.get("text"), body.get("version")
        if not isinstance(text, str) or not isinstance(version, int):
            raise ApiError(400, "`text` must be a string and `version` an integer")
        self._keep_open(path, text, version)
        analysis = self.engine.analyse(path)
        if analysis is None:
            # Closed since by the requests of KEEP_DOCUMENTS other programs: as a newer
            # version would, they overtook this one.
            payload: dict[str, Any] = {"version": version, "superseded": True}
            payload.update(diagnostics=[], errors=0, path=None, graph=None)
        else:
            payload = analysis_payload(analysis, self.folder)
        # The page reloads the map when the world's files changed since it drew it.
        payload["world_stamp"] = world_stamp(self._state(loaded=False))
        return Response.of_json(payload)

    def _keep_open(self, path: Path, text: str, version: int) -> None:
        """The program's new text in the engine; programs not edited lately are closed (their
        text and analysis would otherwise stay for as long as the studio runs)."""
        key = path.resolve()
        with self._documents_lock:
            self._recent.pop(key, None)
            self._recent[key] = None
            while len(self._recent) > KEEP_DOCUMENTS:
                self._recent.popitem(last=False)
            for document in self.engine.documents():
                if document.path not in self._recent:
                    self.engine.close(document.path)
            self.engine.change(path, text, version)

    def save(self, request: Request) -> Response:
        """Refuses (409) when the file on disk is not the one the page opened: `hash` is the
        SHA-256 the page read (None for a new file)."""
        body = request.json()
        path = self._program_path(body.get("path"))
        text, base = body.get("text"), body.get("hash")
        if not isinstance(text, str) or not (base is None or isinstance(base, str)):
            raise ApiError(400, "`text` must be a string and `hash` a string or null")
        data = text.encode("utf-8")
        with self._save_lock:
            on_disk = read_file(path, "the program", PROGRAM_BYTES)
            current = None if on_disk is None else digest(on_disk)
            if current != base:
                raise ApiError(409, "the file changed on disk since it was opened: reload it first")
            try:
                write_atomic(path, data, parents=True)
            except WriteError as exc:
                raise ApiError(500, str(exc)) from None
        return Response.of_json({"hash": digest(data)})

    # --- landmarks --------------------------------------------------------------------------

    def add_landmark(self, request: Request) -> Response:
        from navlang.pano import boxes
        from navlang.pano.declare import declare, locate_pano_box, name_problem

        body = request.json()
        name, keyframe, box = body.get("name"), body.get("keyframe"), body.get("box")
        label, replace = body.get("label"), bool(body.get("replace", False))
        if not isinstance(name, str):
            raise ApiError(400, "`name` must be a landmark name")
        problem = name_problem(name)
        if problem:
            raise ApiError(400, problem)
        if not isinstance(keyframe, int) or isinstance(keyframe, bool):
            raise ApiError(400, "`keyframe` must be an integer")
        if not (isinstance(label, str) or label is None):
            raise ApiError(400, "`label` must be a string")
        if not (isinstance(box, list) and len(box) == 4):
            raise ApiError(400, "`box` must be [u0, v0, u1, v1]")
        if not all(isinstance(x, int | float) and not isinstance(x, bool) for x in box):
            raise ApiError(400, "`box` must hold four numbers")
        pano_box = boxes.PanoBox(*(float(x) for x in box))
        problem = pano_box.problem()
        if problem:
            raise ApiError(400, f"the box {problem}")
        config = self._state(loaded=False).config
        if config is None:
            raise ApiError(422, "the world cannot be read")
        with self._landmark_lock:
            try:
                made = declare(
                    config,
                    name,
                    keyframe,
                    lambda k: locate_pano_box(k, pano_box),
                    label=label or None,
                    replace=replace,
                )
            except DiagnosticError as exc:
                raise _refused(422, exc) from None
            self._write_landmarks(made.write, made.landmark_file, made.thumbnail)
        return Response.of_json(
            {"name": name, "entry": made.entry, "warnings": _diagnostics(made.warnings)}
        )

    def rename_landmark(self, request: Request) -> Response:
        from navlang.pano.declare import name_problem
        from navlang.world.landmark_edit import rename_landmark

        body = request.json()
        old, new = body.get("name"), body.get("new_name")
        if not isinstance(old, str) or not isinstance(new, str) or name_problem(new):
            raise ApiError(400, "`name` and `new_name` must be landmark names")
        self._edit_landmarks(lambda text, shown: rename_landmark(text, shown, old, new))
        return Response.of_json({"name": new})

    def delete_landmark(self, request: Request) -> Response:
        from navlang.world.landmark_edit import remove_landmark

        name = request.json().get("name")
        if not isinstance(name, str):
            raise ApiError(400, "`name` must be a landmark name")
        self._edit_landmarks(lambda text, shown: remove_landmark(text, shown, name))
        return Response.of_json({"deleted": name})

    def _edit_landmarks(self, edit: Any) -> None:
        from navlang.pano.declare import landmark_file
        from navlang.world.files import display_name, read_text

        config = self._state(loaded=False).config
        if config is None:
            raise ApiError(422, "the world cannot be read")
        with self._landmark_lock:
            try:
                path = landmark_file(config)
                new_text = edit(read_text(path), display_name(path))
            except DiagnosticError as exc:
                raise _refused(422, exc) from None
            self._write_landmarks(lambda: write_atomic(path, new_text), path)

    def _write_landmarks(self, write: Any, *paths: Path) -> None:
        """Writes only inside the world's folder (links followed); then the engine reads the
        world again, so the new name is usable in the program at once."""
        for path in paths:
            if not path.resolve().is_relative_to(self.folder):
                raise ApiError(403, f"`{path.name}` would be written outside the world's folder")
        try:
            write()
        except WriteError as exc:
            raise ApiError(500, str(exc)) from None
        self.engine.files_changed([paths[0].resolve()])


def _static_bytes(name: str) -> bytes:
    resource = resources.files("navlang.studio").joinpath("static", name)
    if not resource.is_file():
        raise ApiError(404, "no such file")
    return resource.read_bytes()
