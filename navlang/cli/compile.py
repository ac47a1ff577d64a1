"""`navlang compile`: programs (or a motion-graph JSON) → path files.

Several programs in one call share one loaded world and roadmap per distinct `world.toml`.
Nothing is written for a program with errors; every file is written atomically.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.cli.common import (
    UsageError,
    add_budgets,
    add_common,
    add_start_from,
    claim_stdout,
    emit,
    existing_path,
    existing_program,
    output_file,
    say,
)
from navlang.cli.worlds import add_world_option, world_argument, world_near
from navlang.diagnostics import Diagnostic, DiagnosticError, Severity, error
from navlang.files import SYMLINK_LOOP, what_is, write_atomic
from navlang.names import normal_name
from navlang.report import Sources
from navlang.workspace.worlds import WorldRegistry, WorldState

if TYPE_CHECKING:
    from navlang.compile.execute import StartFrom
    from navlang.compile.path import CompiledPath
    from navlang.lang.motion import MotionGraph
    from navlang.lang.names import ActionTable
    from navlang.roadmap.model import Roadmap
    from navlang.world.model import World

FORMATS = ("json", "csv", "geojson", "nav2-yaml", "ros-path", "rmf-task")
# A graph JSON runs to a few hundred bytes per command of its program (4 MB at most).
GRAPH_LIMIT = 256 * 2**20


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "compile",
        help="compile programs into waypoint path files",
        description="Compile navlang programs into the waypoint path a robot drives (paper "
        "Algorithm 2). Folders are searched for *.nav. By default each program X.nav gets "
        "X.path.json beside it.",
    )
    parser.add_argument("programs", nargs="*", metavar="PROGRAM", help=".nav files or folders")
    add_world_option(parser)
    parser.add_argument("-o", "--output", help="output file (one program only); - for stdout")
    parser.add_argument("--out-dir", help="write the path files under this folder")
    # Not `dest="format"`: common.py reads `args.format` as the diagnostic format on commands
    # whose output is diagnostics.
    parser.add_argument(
        "--format", dest="path_format", choices=FORMATS, default="json", help="path file format"
    )
    parser.add_argument("--graph", help="compile a motion-graph JSON (from `navlang graph`)")
    add_start_from(parser)
    add_budgets(parser, waypoints=True)
    add_common(parser)
    parser.set_defaults(run=run)


# What `world_of` returns; the loading itself is shared with the workspace engine.
LoadedWorld = WorldState


@dataclass
class Outcome:
    """The result of compiling one program: the path (None on errors), its world, and the
    motion graph it ran (pictures draw the regions its avoids keep clear)."""

    path: CompiledPath | None
    diagnostics: list[Diagnostic]
    world: Path | None = None
    graph: MotionGraph | None = None


class Session:
    """Compiles programs, loading each distinct world (and its roadmap) once."""

    def __init__(
        self, world: str | None, start_from: str | None, max_steps: int, max_waypoints: int
    ) -> None:
        self.world_override = world_argument(world) if world else None
        self.start_from = start_from
        self.max_steps = max_steps
        self.max_waypoints = max_waypoints
        self.sources = Sources()
        self.worlds = WorldRegistry()

    def world_of(self, near: Path) -> LoadedWorld | None:
        path = self.world_override or world_near(None, near)
        return self.worlds.state(path) if path is not None else None

    def load(self, entry: LoadedWorld) -> None:
        """Pose graph, map and roadmap: only once a program of this world needs them."""
        self.worlds.load(entry)

    def places(self, world: Path) -> dict[int, str]:
        """The RMF place names of a loaded world's roadmap vertices (as its nav graph names
        them)."""
        from navlang.roadmap.rmf import place_names

        entry = self.worlds.state(world)
        assert entry.world is not None and entry.roadmap is not None
        return place_names(entry.roadmap.ids.tolist(), entry.world.landmarks)

    def compile(
        self, program: Path, display: str, *, graph_input: bool = False, path_format: str = "json"
    ) -> Outcome:
        """`path_format` is the file format the path is for: a 2-D one needs the map plane."""
        from navlang.compile.formats import format_diagnostics
        from navlang.compile.run import compile_graph
        from navlang.lang.graph_json import load_graph
        from navlang.lang.graph_source import graph_source
        from navlang.lang.pipeline import front_end
        from navlang.lang.reader import read_source

        found: list[Diagnostic] = []
        graph: MotionGraph | None
        entry = self.world_of(program)
        if entry is None:
            found.append(
                error(
                    "E514",
                    f"no `world.toml` for `{display}` in its folder or any parent",
                    file=display,
                    help="give the world with `--world PATH`",
                )
            )
        try:
            if graph_input:
                graph = load_graph(
                    read_source(program, display, GRAPH_LIMIT, "a graph JSON file").text, display
                )
                shown = graph_source(graph)
                if shown is None:
                    self.sources.withhold(graph.program)
                else:
                    self.sources.add(shown)
            else:
                source = read_source(program, display)
                self.sources.add(source)
                result = front_end(
                    source,
                    landmarks=entry.table if entry else None,
                    actions=_actions(entry),
                    max_steps=self.max_steps,
                )
                found.extend(result.diagnostics)
                graph = result.graph
        except DiagnosticError as exc:
            return Outcome(None, [*found, *exc.diagnostics])
        except (OSError, UnicodeDecodeError) as exc:
            raise UsageError(f"cannot read {program}: {exc}") from exc
        if entry is None or graph is None:
            # A broken world.toml or landmark file is worth showing with the program's errors.
            return Outcome(None, [*found, *(entry.diagnostics if entry else [])])
        self.load(entry)
        if entry.world is None or entry.roadmap is None:
            return Outcome(None, [*found, *entry.diagnostics], entry.path)
        start = _start_from(self.start_from, entry.world, entry.roadmap)
        ran = compile_graph(
            graph,
            entry.world,
            entry.roadmap,
            start_from=start,
            max_steps=self.max_steps,
            max_waypoints=self.max_waypoints,
        )
        needs = format_diagnostics(entry.world, path_format)
        diagnostics = [*found, *entry.diagnostics, *ran.diagnostics, *needs]
        if any(d.severity is Severity.ERROR for d in needs):
            return Outcome(None, diagnostics, entry.path, graph)
        return Outcome(ran.path, diagnostics, entry.path, graph)


def run(args: argparse.Namespace) -> int:
    from navlang.compile.writers import SUFFIXES, WRITERS, WriteContext

    jobs = _jobs(args)
    if args.output and len(jobs) != 1:
        raise UsageError("-o/--output takes exactly one program; use --out-dir for several")
    if args.output and args.out_dir:
        raise UsageError("give -o/--output or --out-dir, not both")
    if args.output == "-":
        claim_stdout(args, "the path file", "write it to a file with -o FILE")
    elif args.output:
        output_file(args.output)
    targets = [
        _output(args, program, base, SUFFIXES[args.path_format]) for program, _, base in jobs
    ]
    _no_shared_outputs(jobs, targets)
    session = Session(args.world, args.start_from, args.max_steps, args.max_waypoints)
    diagnostics: list[Diagnostic] = []
    for (program, display, _), target in zip(jobs, targets, strict=True):
        outcome = session.compile(
            program, display, graph_input=bool(args.graph), path_format=args.path_format
        )
        diagnostics.extend(outcome.diagnostics)
        if outcome.path is None or outcome.world is None:
            continue
        folder = Path.cwd() if target is None else target.parent
        context = WriteContext(
            relative(program, folder),
            relative(outcome.world, folder),
            session.places(outcome.world) if args.path_format == "rmf-task" else None,
        )
        text = WRITERS[args.path_format](outcome.path, context)
        diagnostics += dropped_actions(outcome.path, args.path_format)
        if target is None:
            sys.stdout.write(text)
            continue
        write_atomic(target, text, parents=bool(args.out_dir))
        say(args, f"wrote {target.as_posix()}: {outcome.path.summary()}")
    return emit(args, diagnostics, session.sources)


def _no_shared_outputs(
    jobs: list[tuple[Path, str, Path | None]], targets: list[Path | None]
) -> None:
    seen: dict[Path, str] = {}
    for (_, display, _), target in zip(jobs, targets, strict=True):
        if target is None:
            continue
        _no_symlink_loop(target)
        key = target.resolve()
        if key in seen and seen[key] != display:
            raise UsageError(f"`{seen[key]}` and `{display}` would both be written to {target}")
        seen[key] = display


def _no_symlink_loop(target: Path) -> None:
    # `resolve` raises RuntimeError on a loop; said here, before anything is built, naming the
    # link that loops (the file itself or a folder above it, as with `--out-dir LOOP`).
    if what_is(target) != "a symlink loop":
        return
    chain = [*reversed(target.parents), target]
    link = next((p for p in chain if what_is(p) == "a symlink loop"), target)
    which = "it" if link == target else link.as_posix()
    raise UsageError(f"cannot write {target.as_posix()}: {which} is a {SYMLINK_LOOP}")


def relative(path: Path, folder: Path) -> str:
    """`path` as a POSIX path relative to `folder` (the output file's folder)."""
    return Path(os.path.relpath(path.resolve(), folder.resolve())).as_posix()


def find_programs(paths: list[str]) -> list[tuple[Path, str, Path | None]]:
    """(program, display name, the folder it was found under) for files and folders given;
    folders are searched recursively for *.nav, in sorted order."""
    out: list[tuple[Path, str, Path | None]] = []
    for text in paths:
        path = existing_program(text)
        if path.is_dir():
            out += [(p, p.as_posix(), path) for p in sorted(path.rglob("*.nav")) if p.is_file()]
        else:
            out.append((path, path.as_posix(), None))
    return out


def _jobs(args: argparse.Namespace) -> list[tuple[Path, str, Path | None]]:
    if args.graph:
        if args.programs:
            raise UsageError("give programs or --graph, not both")
        graph = existing_path(args.graph)
        return [(graph, graph.as_posix(), None)]
    if not args.programs:
        raise UsageError("no programs given")
    jobs = find_programs(args.programs)
    if not jobs:
        raise UsageError("no .nav programs found in " + ", ".join(args.programs))
    return jobs


def _output(args: argparse.Namespace, program: Path, base: Path | None, suffix: str) -> Path | None:
    """The file to write, or None for stdout."""
    if args.output == "-":
        return None
    if args.output:
        return Path(args.output)
    stem = program.name.removesuffix(".json").removesuffix(".graph").removesuffix(".nav")
    name = program.with_name(stem + suffix)
    if args.out_dir:
        inner = name.relative_to(base) if base is not None else Path(name.name)
        return Path(args.out_dir) / inner
    return name


def _start_from(text: str | None, world: World, roadmap: Roadmap) -> StartFrom | None:
    from navlang.compile.execute import StartFrom
    from navlang.diagnostics import suggestion_help

    if text is None:
        return None
    if text.startswith("node:"):
        try:
            node = int(text.removeprefix("node:"))
        except ValueError:
            raise UsageError(f"--from {text}: expected node:ID with an integer id") from None
        if not roadmap.has_node(node):
            raise UsageError(f"--from {text}: the roadmap has no node {node}")
        return StartFrom(roadmap.index(node), f"node {node}")
    landmark = world.landmarks.get(normal_name(text))
    if landmark is None:
        hint = suggestion_help(text, world.landmarks)
        raise UsageError(
            f"--from: no landmark `{text}` in the world" + (f" ({hint})" if hint else "")
        )
    return StartFrom(roadmap.index(landmark.node), f"`{text}`", text)


def _actions(entry: LoadedWorld | None) -> ActionTable | None:
    """The actions the world declares, for the front end's `do` checks."""
    if entry is None or entry.config is None:
        return None
    from navlang.lang.names import ActionTable

    return ActionTable(entry.config.path.as_posix(), entry.config.action_spans())


def dropped_actions(path: CompiledPath, path_format: str) -> list[Diagnostic]:
    """W530 when the format has no place for the path's `wait` and `do` (poses only)."""
    from navlang.compile.writers import POSES_ONLY
    from navlang.diagnostics import warning

    if path_format not in POSES_ONLY or not path.actions:
        return []
    first = path.actions[0]
    # Each statement once, in source order (a loop runs it several times).
    places = sorted({(a.line, a.column): a.command for a in path.actions}.items())
    listed = [f"`{command}` at {line}:{column}" for (line, column), command in places]
    runs, statements = len(path.actions), len(places)
    dropped = f"{runs} dropped"
    if runs != statements:  # the notes list statements, the count is of their runs
        dropped += f" ({statements} statements, run {runs} times in all)"
    return [
        warning(
            "W530",
            f"`{path_format}` cannot carry actions: {dropped}",
            first.span,
            "not in the output file",
            notes=["dropped: " + ", ".join(listed)],
            help="`--format json`, `csv` or `rmf-task` keep the actions",
            file=path.program,
        )
    ]
