"""`navlang render`: the roadmap view (paper Figs. 6 and 8) as PNG or SVG.

The program is compiled exactly as `navlang compile` does (its `Session` loads world, roadmap
and program); nothing is written when anything has errors.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    UsageError,
    add_budgets,
    add_common,
    emit,
    existing_program,
    output_file,
    say,
)
from navlang.cli.worlds import add_world_option
from navlang.diagnostics import Diagnostic, Severity
from navlang.files import write_atomic

if TYPE_CHECKING:
    from navlang.cli.compile import Session
    from navlang.lang.motion import MotionGraph
    from navlang.render.scene import Scene

SUFFIXES = (".png", ".svg")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "render",
        help="draw a compiled path (or the roadmap) over the map as PNG or SVG",
        description="Draw the map top-down with the roadmap, the landmarks and the compiled "
        "path, each segment in its command's colour. The picture format follows the suffix of "
        "-o (.png or .svg).",
    )
    parser.add_argument("program", nargs="?", metavar="PROGRAM", help="the .nav program")
    add_world_option(parser)
    parser.add_argument("-o", "--output", required=True, help="picture file: FILE.png or FILE.svg")
    parser.add_argument(
        "--roadmap-only",
        action="store_true",
        help="draw only the roadmap and landmarks (the program may then be omitted)",
    )
    parser.add_argument(
        "--ids",
        action="store_true",
        help="label nodes with their ids (where a label fits without overlapping another)",
    )
    add_budgets(parser, waypoints=True)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from navlang.cli.compile import Session

    output = Path(args.output)
    suffix = output.suffix.lower()
    if suffix not in SUFFIXES:
        raise UsageError(f"-o {args.output}: the picture must end in .png or .svg")
    output_file(args.output)
    if args.program is None and not args.roadmap_only:
        raise UsageError("no program given (or use --roadmap-only)")
    program = existing_program(args.program) if args.program is not None else None
    if program is not None and not program.is_file():
        raise UsageError(f"{args.program} is not a file")
    session = Session(args.world, None, args.max_steps, args.max_waypoints)
    if args.roadmap_only:
        scene, diagnostics = _roadmap(session, program, args.ids)
    else:
        assert program is not None
        scene, diagnostics = _path(session, program, args.ids)
    if scene is None or any(d.severity is Severity.ERROR for d in diagnostics):
        return max(emit(args, diagnostics, session.sources), EXIT_INPUT)
    write_picture(scene, output, args)
    return emit(args, diagnostics, session.sources)


def write_picture(scene: Scene, output: Path, args: argparse.Namespace) -> None:
    """Draw `scene` in the format of `output`'s suffix (one of SUFFIXES) and write it."""
    if output.suffix.lower() == ".png":
        from navlang.render.png import render_png

        write_atomic(output, render_png(scene))
    else:
        from navlang.render.svg import render_svg

        write_atomic(output, render_svg(scene))
    say(args, f"wrote {output.as_posix()}")


def write_graph_picture(
    graph: MotionGraph, title: str, output: Path, args: argparse.Namespace
) -> int:
    """`navlang graph -o FILE.png|FILE.svg`: the motion-command graph (paper Fig. 7)."""
    from navlang.render.graph_picture import graph_scene

    write_picture(graph_scene(graph, title=title), output, args)
    return EXIT_OK


def _roadmap(
    session: Session, program: Path | None, ids: bool
) -> tuple[Scene | None, list[Diagnostic]]:
    from navlang.render.picture import roadmap_scene

    entry = session.world_of(program if program is not None else Path.cwd())
    if entry is None:
        raise UsageError("no world.toml in the current folder or its parents; give --world")
    session.load(entry)
    if entry.world is None or entry.roadmap is None:
        return None, entry.diagnostics
    title = f"{_world_name(entry.path)} roadmap"
    return roadmap_scene(entry.world, entry.roadmap, title=title, ids=ids), entry.diagnostics


def _path(session: Session, program: Path, ids: bool) -> tuple[Scene | None, list[Diagnostic]]:
    from navlang.render.picture import path_scene

    outcome = session.compile(program, program.as_posix())
    entry = session.world_of(program)
    if outcome.path is None or entry is None or entry.world is None or entry.roadmap is None:
        return None, outcome.diagnostics
    title = f"{program.name} in {_world_name(entry.path)}"
    scene = path_scene(
        entry.world, entry.roadmap, outcome.path, title=title, graph=outcome.graph, ids=ids
    )
    return scene, outcome.diagnostics


def _world_name(world_toml: Path) -> str:
    """The world's folder name: stable whatever the current folder."""
    return world_toml.resolve().parent.name
