"""`navlang graph PROGRAM`: write the program's motion-command graph as JSON or DOT."""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

from navlang.cli.check import Landmarks, add_program_options, read_program
from navlang.cli.common import (
    EXIT_OK,
    add_common,
    claim_stdout,
    emit,
    existing_program,
    output_file,
)
from navlang.cli.render import SUFFIXES as PICTURES
from navlang.cli.render import write_graph_picture
from navlang.diagnostics import DiagnosticError
from navlang.files import write_atomic
from navlang.report import Sources

FORMATS = ("json", "dot")
_SUFFIXES = {".json": "json", ".dot": "dot", ".gv": "dot"}


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "graph",
        help="write a program's motion-command graph (JSON or DOT)",
        description="Check a program and write its motion-command graph: JSON "
        "(navlang.graph/2, which `navlang compile` also reads, as it does /1) or Graphviz DOT.",
    )
    parser.add_argument("program", metavar="PROGRAM", help="the .nav program")
    parser.add_argument(
        "--format",
        choices=FORMATS,
        default=None,
        help="output format (default: from the -o suffix, else json)",
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    add_program_options(parser)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from navlang.lang.dot import to_dot
    from navlang.lang.graph_json import dump_graph
    from navlang.lang.pipeline import front_end

    path = existing_program(args.program)
    if args.output:
        output_file(args.output)
    else:
        claim_stdout(args, "the graph", "write it to a file with -o FILE")
    landmarks = Landmarks(args)
    sources = Sources()
    try:
        source = read_program(path, args.program)
    except DiagnosticError as exc:
        return emit(args, landmarks.diagnostics + list(exc.diagnostics), sources)
    sources.add(source)
    result = front_end(source, landmarks=landmarks.table(path), max_steps=args.max_steps)
    code = emit(args, landmarks.diagnostics + result.diagnostics, sources)
    if result.graph is None or code != EXIT_OK:
        return code
    if args.output and Path(args.output).suffix.lower() in PICTURES:
        return write_graph_picture(result.graph, path.name, Path(args.output), args)
    fmt = args.format or _SUFFIXES.get(Path(args.output or "").suffix.lower(), "json")
    graph = result.graph
    if args.output:
        folder = os.path.dirname(os.path.abspath(args.output))
        relative = os.path.relpath(os.path.abspath(args.program), folder)
        graph = dataclasses.replace(graph, program=Path(relative).as_posix())
    text = dump_graph(graph) if fmt == "json" else to_dot(graph)
    if args.output:
        write_atomic(Path(args.output), text)
    else:
        sys.stdout.write(text)
    return EXIT_OK
