"""`navlang fmt PATHS... [--check] [--diff]`: rewrite programs in the canonical style."""

from __future__ import annotations

import argparse
import difflib
import sys

from navlang.cli.check import program_paths, read_program
from navlang.cli.common import EXIT_INPUT, add_common, claim_stdout, emit
from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.files import write_atomic
from navlang.report import Sources


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "fmt",
        help="format programs in the canonical style",
        description="Rewrite .nav programs in navlang's one canonical style, keeping every "
        "comment. A file with syntax errors is left alone.",
    )
    parser.add_argument("paths", nargs="+", metavar="PATH", help=".nav files or folders of them")
    parser.add_argument(
        "--check", action="store_true", help="change nothing; fail if a file is not formatted"
    )
    parser.add_argument(
        "--diff", action="store_true", help="change nothing; print what would change"
    )
    add_common(parser, diagnostic_format=True)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from navlang.lang.formatter import format_program
    from navlang.lang.pipeline import front_end

    if args.diff:
        claim_stdout(args, "the diff", "use --check for diagnostics alone")
    sources = Sources()
    diagnostics: list[Diagnostic] = []
    changed = 0
    for path, display in program_paths(args.paths):
        try:
            source = read_program(path, display)
        except DiagnosticError as exc:
            diagnostics += exc.diagnostics
            continue
        sources.add(source)
        result = front_end(source)
        if result.program is None:
            diagnostics += result.diagnostics
            continue
        formatted = format_program(result.program, source)
        if formatted == source.text:
            continue
        changed += 1
        if args.diff:
            sys.stdout.write(_diff(display, source.text, formatted))
        if args.check:
            diagnostics.append(_not_formatted(source.name, source.text, formatted))
        elif not args.diff:
            write_atomic(path, formatted)
            print(f"reformatted {display}", file=sys.stderr)
    code = emit(args, diagnostics, sources)
    if changed and (args.check or args.diff):
        return EXIT_INPUT
    return code


def _diff(display: str, before: str, after: str) -> str:
    lines = difflib.unified_diff(
        before.splitlines(keepends=True),
        after.splitlines(keepends=True),
        fromfile=f"{display} (original)",
        tofile=f"{display} (formatted)",
    )
    return "".join(line if line.endswith("\n") else line + "\n" for line in lines)


def _not_formatted(name: str, before: str, after: str) -> Diagnostic:
    from navlang.source import SourceFile

    source = SourceFile(name, before)
    help = f"run `navlang fmt {name}`"
    # The formatter writes LF: a CRLF file differs on every line, which says nothing useful.
    crlf = "\r\n" in before and "\r\n" not in after
    if crlf:
        number = before.count("\n", 0, before.index("\r\n")) + 1
        before = before.replace("\r\n", "\n")
        if before == after:
            start = source.line_starts[number - 1]
            return error(
                "E050",
                "file is not formatted: line endings would change from CRLF to LF",
                source.span(start, start + len(source.line_text(number))),
                "this line ends in CRLF (`\\r\\n`)",
                help=help,
            )
    old, new = before.splitlines(), after.splitlines()
    line = next((i for i, (a, b) in enumerate(zip(old, new, strict=False)) if a != b), None)
    if line is None:
        line = min(len(old), len(new))
    number = min(line + 1, source.line_count)
    text = source.line_text(number)
    start = source.line_starts[number - 1]
    return error(
        "E050",
        "file is not formatted",
        source.span(start, start + len(text)),
        "formatting changes this line" if line < len(old) else "formatting changes the end",
        notes=["line endings would also change from CRLF to LF"] if crlf else [],
        help=help,
    )
