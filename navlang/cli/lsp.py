"""`navlang lsp`: start the language server on stdin/stdout (the editor runs this command).

The command line only launches the server; everything it does lives in `navlang.lsp` over the
workspace engine.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from navlang.cli.common import EXIT_OK, UsageError, add_budgets
from navlang.cli.worlds import add_world_option, world_argument


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "lsp",
        help="run the language server (for editors) on stdin/stdout",
        description="Run the navlang language server over stdio: diagnostics as you type, "
        "landmark completion, hover, go to definition, references, rename, formatting, quick "
        "fixes, outline and inlay hints. Each program's world is found from its folder upward "
        "unless --world is given. See docs/editors.md.",
    )
    parser.add_argument("--stdio", action="store_true", help="accepted for editors that pass it")
    add_world_option(parser)
    add_budgets(parser, waypoints=True)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    world = world_argument(args.world) if args.world else None
    try:
        from navlang.lsp.server import serve
    except ImportError as exc:
        raise UsageError(
            f"`navlang lsp` needs the `lsp` extra ({exc.name} is not installed): "
            "pip install 'navlang[lsp]'"
        ) from None
    serve(Path(world) if world else None, args.max_steps, args.max_waypoints)
    return EXIT_OK
