"""Making a studio server: the engine, the routes and the HTTP server, with a fresh token."""

from __future__ import annotations

from pathlib import Path

from navlang.files import read_regular
from navlang.lang.reader import MAX_BYTES as PROGRAM_BYTES
from navlang.studio.app import Studio
from navlang.studio.http import StudioServer
from navlang.studio.security import new_token
from navlang.workspace.engine import BUDGET, Workspace


def make_server(
    world: Path,
    program: str | None = None,
    *,
    host: str = "127.0.0.1",
    port: int = 0,
    max_steps: int = BUDGET,
    max_waypoints: int = BUDGET,
) -> StudioServer:
    """A bound server (not yet serving) for the `world.toml` `world`; `program` is relative
    to the world's folder. Port 0 picks a free port."""
    token = new_token()
    engine = Workspace(world, max_steps=max_steps, max_waypoints=max_waypoints)
    studio = Studio(world, program, engine, token)
    server = StudioServer(host, port, token, studio)
    warm(studio)
    return server


def warm(studio: Studio) -> None:
    """Load the world, build its roadmap and analyse the program once before the URL is
    printed, so the page's first requests find the stages loaded (the first compile in a
    process also imports the compiler)."""
    studio.engine.loaded_world(studio.world)
    if studio.program is None:
        return
    path = studio.folder / studio.program
    try:
        # Read as the page's request reads it: a regular file under the program size limit.
        text = read_regular(path, PROGRAM_BYTES).decode("utf-8")
    except (OSError, UnicodeDecodeError):  # ReadError is an OSError
        return  # the page reports it when it opens the program
    studio.engine.open(path, text, 0)
    studio.engine.analyse(path)


def url(server: StudioServer) -> str:
    host = server.bound_host
    shown = f"[{host}]" if ":" in host else host
    return f"http://{shown}:{server.bound_port}/?token={server.token}"
