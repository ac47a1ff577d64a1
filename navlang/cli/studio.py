"""`navlang studio`: the paper's visual interface as a local web app (see docs/studio.md)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from navlang.cli.common import EXIT_OK, UsageError, add_budgets, existing_path
from navlang.cli.worlds import add_world_option, world_near


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "studio",
        help="look around the world, crop landmarks and edit programs in the browser",
        description="Start the studio, a local web app, and print its URL (with the session "
        "token) as the first line. Ctrl-C stops it.",
    )
    parser.add_argument(
        "target", nargs="?", default=".", metavar="PROGRAM|FOLDER", help="a .nav file or folder"
    )
    add_world_option(parser)
    parser.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback)")
    parser.add_argument("--port", type=int, default=0, help="port (default: any free port)")
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser")
    parser.add_argument(
        "--allow-remote",
        action="store_true",
        help="allow a --host other than loopback (anyone who can reach it and has the URL "
        "can read the world and write its programs)",
    )
    add_budgets(parser, waypoints=True)
    parser.add_argument("--debug", action="store_true", help="log every request to stderr")
    parser.set_defaults(run=run)


def _target(args: argparse.Namespace) -> tuple[Path, str | None]:
    """The `world.toml` and the program relative to its folder (None for a folder)."""
    target = existing_path(args.target)
    program = target if target.is_file() else None
    if program is not None and program.suffix != ".nav":
        raise UsageError(f"{args.target}: a program is a .nav file")
    world = world_near(args.world, target.parent if program else target)
    if world is None:
        raise UsageError("no world.toml here or in any parent folder (pass --world)")
    folder = world.resolve().parent
    if program is None:
        return world, None
    resolved = program.resolve()
    if not resolved.is_relative_to(folder):
        raise UsageError(f"{args.target} lies outside the world's folder {folder}")
    return world, resolved.relative_to(folder).as_posix()


def run(args: argparse.Namespace) -> int:
    import webbrowser

    from navlang.studio.security import is_loopback
    from navlang.studio.server import make_server, url

    if not is_loopback(args.host) and not args.allow_remote:
        raise UsageError(f"--host {args.host} is not a loopback address: add --allow-remote")
    if not 0 <= args.port <= 65535:
        raise UsageError("--port must lie in 0..65535")
    world, program = _target(args)
    try:
        server = make_server(
            world,
            program,
            host=args.host,
            port=args.port,
            max_steps=args.max_steps,
            max_waypoints=args.max_waypoints,
        )
    except OSError as exc:
        raise UsageError(f"cannot listen on {args.host}:{args.port}: {exc.strerror}") from None
    server.verbose = args.debug
    address = url(server)
    print(address, flush=True)
    if not is_loopback(args.host):
        print(
            f"navlang: warning: the studio listens on {args.host}: anyone who can reach it "
            "and has the URL can read this world and write its programs",
            file=sys.stderr,
        )
    if not args.no_browser:
        webbrowser.open(address)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        print("navlang: studio stopped", file=sys.stderr)
    finally:
        server.server_close()
    return EXIT_OK
