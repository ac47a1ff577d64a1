"""`navlang landmark find NAME | --all [--save] [--format text|json]`: find landmarks in
every keyframe image of the world (navlang.pano.search), and with --save write where each
was seen into the landmark file as `seen_from`."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from navlang.cli.common import add_common, claim_stdout, emit, say
from navlang.cli.pano import world_config
from navlang.cli.worlds import add_world_option
from navlang.diagnostics import DiagnosticError, Severity, error, suggestion_help
from navlang.files import write_atomic
from navlang.names import normal_name
from navlang.report import Sources
from navlang.source import SourceFile

if TYPE_CHECKING:
    from navlang.pano.search import Result, Sighting


def add_parser(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    find = commands.add_parser(
        "find",
        help="find landmarks in every keyframe image (image matching)",
        description="Match each landmark's crop against every keyframe camera image of the "
        "world and report where it is seen: keyframe, camera, box, match score and the "
        "keypose's distance to the landmark's node. Image features are kept in the user "
        "cache (NAVLANG_CACHE_DIR), so a second run is fast.",
    )
    which = find.add_mutually_exclusive_group(required=True)
    which.add_argument("name", nargs="?", help="landmark name")
    which.add_argument("--all", action="store_true", help="every landmark of the world")
    find.add_argument(
        "--save", action="store_true", help="write the sightings into the landmark file"
    )
    find.add_argument("--format", choices=("text", "json"), default="text")
    add_world_option(find, over_programs=False)
    add_common(find)
    find.set_defaults(run=run_find)


def _cache() -> Any:
    from navlang.pano.feature_cache import FOLDER, FeatureCache
    from navlang.world.name_cache import cache_dir

    folder = cache_dir()
    return None if folder is None else FeatureCache(folder / FOLDER)


def _names(args: argparse.Namespace, landmarks: dict[str, Any], display: str) -> list[str]:
    if args.all:
        return list(landmarks)
    key = normal_name(args.name)
    if key not in landmarks:
        raise DiagnosticError(
            [
                error(
                    "E615",
                    f"no landmark `{args.name}` in the landmark file",
                    file=display,
                    help=suggestion_help(args.name, [m.name for m in landmarks.values()]),
                )
            ]
        )
    return [key]


def sighting_json(s: Sighting) -> dict[str, Any]:
    return {
        "keyframe": s.keyframe,
        "camera": s.camera,
        "bbox": list(s.bbox),
        "inliers": s.inliers,
        "ratio": s.ratio,
        "distance": s.distance,
        "via": None if s.via is None else {"keyframe": s.via[0], "camera": s.via[1]},
    }


def _saved(s: Sighting) -> dict[str, Any]:
    """A sighting as the landmark file keeps it (docs/formats.md): no distance, which
    belongs to the pose graph, not to the images."""
    entry: dict[str, Any] = {"keyframe": s.keyframe}
    if s.camera is not None:
        entry["camera"] = s.camera
    entry.update(bbox=list(s.bbox), inliers=s.inliers, ratio=s.ratio)
    return entry


def _text(result: Result, names: list[str], spelled: dict[str, str]) -> str:
    lines = []
    for name in names:
        sightings = result.sightings.get(name)
        if sightings is None:
            lines.append(f"{spelled[name]}: not searched (see the warning)")
            continue
        keyframes = len({s.keyframe for s in sightings})
        lines.append(
            f"{spelled[name]}: seen in {len(sightings)} image(s) of {keyframes} keyframe(s)"
        )
        for s in sightings:
            camera = "-" if s.camera is None else str(s.camera)
            bbox = ", ".join(str(v) for v in s.bbox)
            via = (
                ""
                if s.via is None
                else f"  (via keyframe {s.via[0]}"
                + (")" if s.via[1] is None else f" camera {s.via[1]})")
            )
            lines.append(
                f"  keyframe {s.keyframe:<5} camera {camera:<2} bbox [{bbox}]  inliers "
                f"{s.inliers:<4} ratio {s.ratio:.3f}  {s.distance:.2f} m from its node{via}"
            )
    return "".join(line + "\n" for line in lines)


def run_find(args: argparse.Namespace) -> int:
    from navlang.pano.declare import landmark_file
    from navlang.pano.search import search
    from navlang.world.files import display_name, read_text
    from navlang.world.landmark_edit import set_seen_from
    from navlang.world.landmarks import parse_landmark_file
    from navlang.world.load import load_world

    if args.format == "json":
        claim_stdout(args, "the sightings", "use --error-format text")
    try:
        config = world_config(args)
        path = landmark_file(config)
        if config.keyframes is None:
            raise DiagnosticError(
                [
                    error(
                        "E605",
                        "the world has no keyframe images",
                        file=display_name(config.path),
                        help='add `keyframes = "keyframes"` to `world.toml`',
                    )
                ]
            )
        world = load_world(config)
        display = display_name(path)
        text = read_text(path, display)
        entries = parse_landmark_file(path, display, text).entries
        names = _names(args, world.landmarks, display)
        spans = {name: entry.span for name, entry in entries.items()}
        result = search(world, names, spans, _cache())
    except DiagnosticError as exc:
        return emit(args, exc.diagnostics, Sources())
    spelled = {name: world.landmarks[name].name for name in names}
    if args.format == "json":
        document = [
            {"name": spelled[name], "sightings": [sighting_json(s) for s in sightings]}
            for name, sightings in result.sightings.items()
        ]
        sys.stdout.write(json.dumps(document, indent=2, ensure_ascii=False) + "\n")
    else:
        sys.stdout.write(_text(result, names, spelled))
    tell = _teller(args)
    if result.sightings:  # else nothing was searched, and the warnings say why
        tell(f"searched {result.images} image(s) of {result.keyframes} keyframe(s)")
    problems = list(result.diagnostics)
    if args.save and any(d.severity is Severity.ERROR for d in problems):
        tell(f"not saved: some images could not be read, so {display} keeps its sightings")
    elif args.save:
        try:
            found = {spelled[n]: [_saved(s) for s in seen] for n, seen in result.sightings.items()}
            write_atomic(path, set_seen_from(text, display, found))
            tell(f"wrote the sightings of {len(found)} landmark(s) to {display}")
        except DiagnosticError as exc:
            problems += exc.diagnostics
    # The spans are in the file as it was read, which --save may just have changed.
    sources = Sources()
    sources.add(SourceFile(display, text))
    return emit(args, problems, sources)


def _teller(args: argparse.Namespace) -> Callable[[str], None]:
    """Lines for people: on stderr when stdout holds the JSON sightings."""
    if args.format != "json":
        return lambda line: say(args, line)

    def tell(line: str) -> None:
        sys.stderr.write(line + "\n")

    return tell
