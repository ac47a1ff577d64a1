"""`navlang roadmap [--world W] [--format text|json] [--export FILE.geojson|FILE.dot]`:
build the world's roadmap (paper Algorithm 1) and report it; optionally export it.

The world is `--world` (a `world.toml` or its folder), else the nearest `world.toml` in the
current folder or its parents (DECISIONS: World discovery).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from navlang.cli.checked import shown_path
from navlang.cli.common import (
    EXIT_INPUT,
    UsageError,
    add_common,
    claim_stdout,
    emit,
    human_stream,
    positive_int,
)
from navlang.cli.lookup import add_lookup_options, check_lookup_options, lookup_listing
from navlang.cli.worlds import add_world_option, world_near
from navlang.diagnostics import Diagnostic, DiagnosticError, error
from navlang.files import write_atomic

if TYPE_CHECKING:
    from navlang.cachedir import CacheFolder
    from navlang.roadmap.model import Roadmap
    from navlang.world.model import World

EXPORT_SUFFIXES = (".geojson", ".dot", ".nav_graph.yaml")
CACHE_ENV = "NAVLANG_CACHE_DIR"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "roadmap",
        help="build the world's roadmap and report it",
        description="Build the roadmap of a world (pose graph plus nearest-neighbour edges, "
        "checked against the map) and print nodes, edges by kind, edges dropped by the "
        "collision check, connected components and where the landmarks sit.",
    )
    add_world_option(parser, over_programs=False)
    # Its own dest: `args.format` would also pick the diagnostic format (cli.common).
    parser.add_argument(
        "--format",
        dest="report_format",
        choices=("text", "json"),
        default="text",
        help="report format (default: text); diagnostics follow --error-format",
    )
    parser.add_argument(
        "--export",
        metavar="FILE",
        help="also write the roadmap: FILE.geojson (Nav2 route graph), FILE.nav_graph.yaml "
        "(Open-RMF navigation graph) or FILE.dot (Graphviz)",
    )
    add_lookup_options(parser)
    add_cache_options(parser)
    add_common(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    check_lookup_options(args)
    export = Path(args.export) if args.export else None
    if args.report_format == "json":
        claim_stdout(args, "the JSON report", "use --format text, whose report then goes to stderr")
    if export is not None and not export.name.lower().endswith(EXPORT_SUFFIXES):
        raise UsageError(
            f"--export writes .geojson, .nav_graph.yaml or .dot files, not `{export.name}`"
        )
    world_file = world_near(args.world, Path("."))
    if world_file is None:
        missing = error(
            "E402",
            "no `world.toml` in the current folder or any parent",
            help="run in a world's folder, or give the world with `--world PATH`",
        )
        return emit(args, [missing])

    from navlang.roadmap.report import report_text, report_warnings, roadmap_report
    from navlang.world.config import load_config
    from navlang.world.load import load_world

    diagnostics: list[Diagnostic] = []
    try:
        cache = cache_option(args)
        world = load_world(load_config(world_file), cache)
        diagnostics.extend(world.warnings)
        roadmap = roadmap_for(world, cache, Progress(sys.stderr))
    except DiagnosticError as exc:
        return max(emit(args, [*diagnostics, *exc.diagnostics]), EXIT_INPUT)

    listing = lookup_listing(args, roadmap, world)
    if listing is not None:
        out = sys.stdout if args.report_format == "json" else human_stream(args)
        out.write(listing)
        out.flush()
        return emit(args, diagnostics)
    display = shown_path(world_file)
    report = roadmap_report(roadmap, world, display)
    landmarks = world.config.landmarks
    diagnostics.extend(report_warnings(report, shown_path(landmarks) if landmarks else None))
    if export is not None:
        try:
            text = _export_text(roadmap, world, export)
        except DiagnosticError as exc:
            return max(emit(args, [*diagnostics, *exc.diagnostics]), EXIT_INPUT)
        write_atomic(export, text)
    # The text report is for people: on stderr when the diagnostics document holds stdout.
    out = sys.stdout if args.report_format == "json" else human_stream(args)
    if args.report_format == "json":
        out.write(json.dumps(report, indent=2, allow_nan=False) + "\n")
    else:
        out.write(report_text(report))
        if export is not None:
            out.write(f"wrote {export.as_posix()}\n")
    out.flush()
    return emit(args, diagnostics)


def roadmap_for(
    world: World, cache: CacheFolder | None, progress: Progress | None = None
) -> Roadmap:
    """The world's roadmap: from the cache folder when it holds the entry for exactly these
    inputs, else built (and then stored there); see `navlang.roadmap.store`."""
    from navlang.roadmap.store import cached_roadmap

    try:
        return cached_roadmap(world, cache, progress)
    finally:
        if progress is not None:
            progress.close()


def _export_text(roadmap: Any, world: World, export: Path) -> str:
    from navlang.roadmap.crossings import pose_graph_crossings
    from navlang.roadmap.export import DOT_MAX_NODES, dot, nav2_geojson, too_big_for_dot
    from navlang.roadmap.report import collision_check_state
    from navlang.world.config import value_span
    from navlang.world.plane import require_map_plane

    if export.suffix.lower() == ".geojson":
        require_map_plane(world, "the route graph export (`--export FILE.geojson`)")
        return nav2_geojson(
            roadmap,
            world.config.frame,
            landmarks=landmarks_by_vertex(world),
            crossings=pose_graph_crossings(world),
            checked=collision_check_state(world) == "on",
            ids_from=value_span(world.config.path, "world", "posegraph"),
        )
    if export.name.lower().endswith(".nav_graph.yaml"):
        from navlang.roadmap.rmf import nav_graph_yaml, place_names

        require_map_plane(world, "the RMF navigation graph (`--export FILE.nav_graph.yaml`)")
        names = place_names(roadmap.ids.tolist(), world.landmarks)
        return nav_graph_yaml(roadmap, names, world.config.frame)
    require_map_plane(world, "the DOT picture of the roadmap (`--export FILE.dot`)")
    if too_big_for_dot(roadmap):
        raise UsageError(
            f"the roadmap has {roadmap.node_count} nodes; DOT export is for up to "
            f"{DOT_MAX_NODES} (use a .geojson file)"
        )
    return dot(roadmap)


def add_cache_options(parser: argparse.ArgumentParser) -> None:
    """`--cache-dir` and `--cache-max-mb`, on every command that builds roadmaps."""
    from navlang.cachedir import DEFAULT_MAX_MB

    parser.add_argument(
        "--cache-dir",
        metavar="DIR",
        default=os.environ.get(CACHE_ENV) or None,
        help=f"keep built roadmaps in DIR, keyed by the content of every input (default: "
        f"${CACHE_ENV}, else no cache)",
    )
    parser.add_argument(
        "--cache-max-mb",
        type=positive_int,
        default=DEFAULT_MAX_MB,
        metavar="MB",
        help=f"largest size of the --cache-dir folder; the least recently used roadmaps are "
        f"removed past it (default: {DEFAULT_MAX_MB})",
    )


def cache_option(args: argparse.Namespace) -> CacheFolder | None:
    from navlang.cachedir import CacheFolder, refusal
    from navlang.files import warn

    if not args.cache_dir:
        return None
    folder = Path(args.cache_dir)
    problem = refusal(folder)
    if problem is not None:
        warn(problem)
        return None
    return CacheFolder(folder, args.cache_max_mb * 1024 * 1024)


def landmarks_by_vertex(world: World) -> dict[int, list[str]]:
    """The landmarks on each vertex id, in landmark-file order, spelled as the file does."""
    found: dict[int, list[str]] = {}
    for landmark in world.landmarks.values():
        found.setdefault(landmark.node, []).append(landmark.name)
    return found


class Progress:
    """A one-line progress bar on `stream`, only when it is a terminal and the build has
    run for over a second (short builds print nothing)."""

    DELAY = 1.0
    WIDTH = 30

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.enabled = stream.isatty()
        self.start = time.monotonic()
        self.shown = False

    def __call__(self, fraction: float) -> None:
        if not self.enabled or time.monotonic() - self.start < self.DELAY:
            return
        filled = round(self.WIDTH * min(max(fraction, 0.0), 1.0))
        bar = "#" * filled + "-" * (self.WIDTH - filled)
        self.stream.write(f"\rbuilding roadmap [{bar}] {fraction:4.0%}")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
