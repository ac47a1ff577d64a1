"""`navlang explain PROGRAM`: compile a program and show, statement by statement, how far the
robot drives and how long it takes (the time model of docs/language.md), with the totals.
`navlang explain E201`: what a diagnostic code means, as `rustc --explain` does, from the same
registry as docs/errors.md."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from navlang.cli.common import (
    UsageError,
    add_budgets,
    add_common,
    add_start_from,
    claim_stdout,
    emit,
    existing_program,
)
from navlang.cli.worlds import add_world_option

FORMATS = ("text", "json")
CODE = re.compile(r"[EWew]\d{3}")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "explain",
        help="show each statement's metres and seconds and the program's total",
        description="Compile a program and print one row per executed statement (line, command, "
        "loop iteration, from -> to, metres, seconds, cumulative seconds) and the totals. "
        "Given a diagnostic code (`navlang explain E201`), print what it means instead.",
    )
    parser.add_argument(
        "program", metavar="PROGRAM", help="the .nav program, or a diagnostic code such as E201"
    )
    add_world_option(parser)
    # Not `dest="format"`: common.py reads `args.format` as the diagnostic format.
    parser.add_argument(
        "--format", dest="table_format", choices=FORMATS, default="text", help="output format"
    )
    add_start_from(parser)
    add_budgets(parser, waypoints=True)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if CODE.fullmatch(args.program) and not Path(args.program).exists():
        return _explain_code(args, args.program.upper())
    from navlang.cli.compile import Session
    from navlang.compile.explain import explain_json, explain_text

    program = existing_program(args.program)
    if not program.is_file():
        raise UsageError(f"{args.program} is not a file")
    claim_stdout(args, "the explanation", "use --error-format text")
    session = Session(args.world, args.start_from, args.max_steps, args.max_waypoints)
    outcome = session.compile(program, args.program)
    code = emit(args, outcome.diagnostics, session.sources)
    if outcome.path is not None:
        if args.table_format == "json":
            sys.stdout.write(explain_json(outcome.path, program.as_posix()))
        else:
            sys.stdout.write(explain_text(outcome.path))
    return code


def _explain_code(args: argparse.Namespace, code: str) -> int:
    import json
    import textwrap

    from navlang.codes import all_codes

    codes = all_codes()
    if code not in codes:
        # Codes are numbered by stage, so the neighbours of the same hundred are the likely ones.
        near = [known for known in codes if known[:2] == code[:2]]
        hint = f"the {code[:2]}xx codes are {', '.join(near)}" if near else "see docs/errors.md"
        raise UsageError(f"navlang has no diagnostic code {code}; {hint}")
    claim_stdout(args, "the explanation", "use --error-format text")
    area, doc = codes[code]
    if args.table_format == "json":
        entry = {"code": code, "area": area, "title": doc.title}
        entry |= {"explanation": doc.explanation.strip(), "example": doc.example.strip("\n")}
        sys.stdout.write(json.dumps(entry, indent=2, ensure_ascii=False) + "\n")
        return 0
    lines = [f"{code}: {doc.title} ({area})", ""]
    lines += textwrap.wrap(doc.explanation.strip(), 88, break_on_hyphens=False)
    if doc.example.strip():
        lines += ["", "Example:", textwrap.indent(doc.example.strip("\n"), "    ")]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
