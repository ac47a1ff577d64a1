"""The `navlang` command line: the only place that prints, writes files and picks exit codes.

Each subcommand lives in its own module with `register(subparsers)`; heavy imports (numpy,
scipy, cv2) happen inside the command functions so `navlang check` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from navlang import __version__
from navlang.cli.common import (
    EXIT_USAGE,
    UsageError,
    emit,
    internal_error,
    machine_diagnostics,
    usage_diagnostic,
)
from navlang.cli.places import glued
from navlang.files import GuardedStream, StdoutError, WriteError

# One module per subcommand, in the order `navlang --help` lists them.
COMMANDS = (
    "check",
    "fmt",
    "graph",
    "compile",
    "explain",
    "test",
    "roadmap",
    "pano",
    "landmark",
    "world",
    "render",
    "lsp",
    "studio",
)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; with `only`, just that subcommand's (each module's import is part
    of every start-up, and `navlang check` is meant to be fast)."""
    parser = argparse.ArgumentParser(
        prog="navlang",
        description="Compile robot navigation programs over named landmarks.",
    )
    parser.add_argument("--version", action="version", version=f"navlang {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS if only is None else (only,):
        importlib.import_module(f"navlang.cli.{name}").register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = glued(sys.argv[1:] if argv is None else argv)
    command = argv[0] if argv and argv[0] in COMMANDS else None
    args = build_parser(command).parse_args(argv)
    stdout = sys.stdout
    guarded = sys.stdout = GuardedStream(stdout)
    try:
        code: int = args.run(args)
        sys.stdout.flush()
    except (UsageError, WriteError) as exc:
        print(f"navlang: error: {exc}", file=sys.stderr)
        if machine_diagnostics(args) and not guarded.written and not isinstance(exc, StdoutError):
            # A CI step reading the document from stdout gets one whatever went wrong.
            emit(args, [usage_diagnostic(exc)], summary=False)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("navlang: interrupted", file=sys.stderr)
        return EXIT_USAGE
    except Exception:
        return internal_error(getattr(args, "debug", False))
    finally:
        sys.stdout = stdout
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
