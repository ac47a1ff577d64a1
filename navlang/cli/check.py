"""`navlang check PATHS...`: parse and check programs, with names resolved against the world's
landmark file when there is one. Also the program and world lookup `fmt` and `graph` share."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from navlang.cli.checked import checked_lines, shown_path
from navlang.cli.common import (
    UsageError,
    add_budgets,
    add_common,
    emit,
    existing_path,
    existing_program,
)
from navlang.cli.worlds import add_world_option, world_argument, world_near
from navlang.diagnostics import Diagnostic, DiagnosticError, Sink
from navlang.report import Sources

if TYPE_CHECKING:
    from navlang.lang.names import ActionTable, LandmarkTable
    from navlang.source import SourceFile


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "check",
        help="check programs for errors without compiling them",
        description="Parse and check .nav programs. Landmark names are checked against the "
        "landmark file of the program's world (found from the program's folder upward), "
        "of --world, or --landmarks.",
    )
    parser.add_argument("paths", nargs="+", metavar="PATH", help=".nav files or folders of them")
    add_program_options(parser)
    add_common(parser, diagnostic_format=True)
    parser.set_defaults(run=run)


def add_program_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--landmarks", metavar="FILE", help="landmark file to resolve names in")
    add_world_option(parser)
    add_budgets(parser)


def program_paths(texts: list[str]) -> list[tuple[Path, str]]:
    """(path, display) of every program: files as given, folders searched for `*.nav` in
    sorted order; display paths start with the text the user typed."""
    found: list[tuple[Path, str]] = []
    for text in texts:
        path = existing_program(text)
        if not path.is_dir():
            found.append((path, text))
            continue
        inside = sorted(p.relative_to(path) for p in path.rglob("*.nav") if p.is_file())
        if not inside:
            raise UsageError(f"no .nav files in {text}")
        found += [(path / rel, os.path.join(text, rel.as_posix())) for rel in inside]
    return found


def read_program(path: Path, display: str) -> SourceFile:
    """Raises `DiagnosticError` for a bad file, `UsageError` when it cannot be read."""
    from navlang.lang.reader import read_source

    try:
        return read_source(path, display)
    except OSError as exc:
        raise UsageError(f"cannot read {display}: {exc.strerror or exc}") from None


class Landmarks:
    """The landmark table for each program: from --landmarks, --world, or the program's own
    world, each file read once. Problems reading them are collected in `diagnostics`."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.diagnostics: list[Diagnostic] = []
        self._by_world: dict[Path, LandmarkTable | None] = {}
        self._actions: dict[Path, ActionTable | None] = {}
        self._fixed: LandmarkTable | None = None
        self._has_fixed = False
        self.args_world: str | None = None if args.landmarks else args.world
        if args.landmarks:
            self._fixed = self._read(existing_path(args.landmarks))
            self._has_fixed = True
        elif args.world:
            self._fixed = self._world(world_argument(args.world))
            self._has_fixed = True

    def table(self, program: Path) -> LandmarkTable | None:
        if self._has_fixed:
            return self._fixed
        world = world_near(None, program)
        return self._world(world) if world is not None else None

    def actions(self, program: Path) -> ActionTable | None:
        """The actions of the program's world (of --world); None with --landmarks alone or
        without a world, where `do` names are not checked."""
        if self._has_fixed and not self.args_world:
            return None
        world = world_argument(self.args_world) if self.args_world else world_near(None, program)
        if world is None:
            return None
        self._world(world)
        return self._actions.get(world.resolve())

    def _world(self, world: Path) -> LandmarkTable | None:
        key = world.resolve()
        if key not in self._by_world:
            from navlang.world.config import load_config

            try:
                config = load_config(world)
            except DiagnosticError as exc:
                self.diagnostics += exc.diagnostics
                self._by_world[key] = None
            else:
                from navlang.lang.names import ActionTable

                self._by_world[key] = self._read(config.landmarks) if config.landmarks else None
                self._actions[key] = ActionTable(config.path.as_posix(), config.action_spans())
        return self._by_world[key]

    def _read(self, path: Path) -> LandmarkTable | None:
        from navlang.lang.names import LandmarkTable
        from navlang.world.name_cache import landmark_names_and_warnings

        try:
            # The warnings come from the file's `seen_from` lists (two names, one object).
            display, spans, warnings = landmark_names_and_warnings(path)
        except DiagnosticError as exc:
            self.diagnostics += exc.diagnostics
            return None
        self.diagnostics += warnings
        return LandmarkTable(display, spans)


def _against(args: argparse.Namespace, program: Path) -> str | None:
    if args.landmarks:
        return shown_path(Path(args.landmarks))
    world = world_near(args.world, program)
    return shown_path(world) if world is not None else None


def run(args: argparse.Namespace) -> int:
    from navlang.lang.pipeline import front_end

    programs = program_paths(args.paths)
    landmarks = Landmarks(args)
    sources = Sources()
    diagnostics: list[Diagnostic] = []
    against: list[str | None] = []  # what each program's names were checked in
    unread: list[tuple[str, bool]] = []  # (file, is a world) of programs given no names
    for path, display in programs:
        table = landmarks.table(path)
        where = _against(args, path)
        against.append(where if table is not None else None)
        if table is None and where is not None:
            unread.append((where, not args.landmarks))
        try:
            source = read_program(path, display)
        except DiagnosticError as exc:
            diagnostics += exc.diagnostics
            continue
        sources.add(source)
        result = front_end(
            source,
            landmarks=landmarks.table(path),
            actions=landmarks.actions(path),
            max_steps=args.max_steps,
        )
        diagnostics += result.diagnostics
    code = emit(args, landmarks.diagnostics + diagnostics, sources, summary=False)
    every = Sink()
    every.extend(landmarks.diagnostics + diagnostics)
    for line in checked_lines(against, unread, every.error_count(), every.warning_count()):
        print(line, file=sys.stderr)
    return code
