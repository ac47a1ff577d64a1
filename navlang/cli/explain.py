"""`navlang explain PROGRAM`: compile a program and show, statement by statement, how far the
robot drives and how long it takes (the time model of docs/language.md), with the totals."""

from __future__ import annotations

import argparse
import sys

from navlang.cli.common import (
    UsageError,
    add_budgets,
    add_common,
    claim_stdout,
    emit,
    existing_program,
)
from navlang.cli.worlds import add_world_option

FORMATS = ("text", "json")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "explain",
        help="show each statement's metres and seconds and the program's total",
        description="Compile a program and print one row per executed statement (line, command, "
        "loop iteration, from -> to, metres, seconds, cumulative seconds) and the totals.",
    )
    parser.add_argument("program", metavar="PROGRAM", help="the .nav program")
    add_world_option(parser)
    # Not `dest="format"`: common.py reads `args.format` as the diagnostic format.
    parser.add_argument(
        "--format", dest="table_format", choices=FORMATS, default="text", help="output format"
    )
    add_budgets(parser, waypoints=True)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:

    from navlang.cli.compile import Session
    from navlang.compile.explain import explain_json, explain_text

    program = existing_program(args.program)
    if not program.is_file():
        raise UsageError(f"{args.program} is not a file")
    claim_stdout(args, "the explanation", "use --error-format text")
    session = Session(args.world, None, args.max_steps, args.max_waypoints)
    outcome = session.compile(program, args.program)
    code = emit(args, outcome.diagnostics, session.sources)
    if outcome.path is not None:
        if args.table_format == "json":
            sys.stdout.write(explain_json(outcome.path, program.as_posix()))
        else:
            sys.stdout.write(explain_text(outcome.path))
    return code
