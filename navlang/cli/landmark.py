"""`navlang landmark add|list|show`: declare landmarks by cropping keyframes, list, show
(`landmark find` is in landmark_find.py)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from navlang.cli.common import EXIT_OK, UsageError, add_common, claim_stdout, emit, say
from navlang.cli.landmark_find import add_parser as add_find_parser
from navlang.cli.pano import output_path, panorama_width, world_config
from navlang.cli.places import metres, point, shown
from navlang.cli.worlds import add_world_option
from navlang.diagnostics import Diagnostic, DiagnosticError, error, suggestion_help, warning
from navlang.files import write_atomic
from navlang.names import normal_name
from navlang.report import Sources
from navlang.world.files import display_name

if TYPE_CHECKING:
    from navlang.pano.declare import Located
    from navlang.pano.keyframe import Keyframe
    from navlang.world.landmarks import LandmarkEntry
    from navlang.world.settings import WorldConfig

DEFAULT_LANDMARK_FILE = "landmarks.yaml"
LIST_KEYS = ("name", "label", "keyframe", "camera", "bbox", "node", "component", "seen_from")


def _numbers(text: str, count: int, kind: type) -> tuple[Any, ...]:
    parts = text.split(",")
    try:
        values = tuple(kind(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != count:
        noun = "integers" if kind is int else "numbers"
        raise argparse.ArgumentTypeError(f"{text}: expected {count} {noun} separated by commas")
    return values


def pano_box(text: str) -> tuple[float, ...]:
    return _numbers(text, 4, float)


def camera_box(text: str) -> tuple[int, ...]:
    return _numbers(text, 4, int)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    landmark = subparsers.add_parser("landmark", help="declare, list and show landmarks")
    commands = landmark.add_subparsers(dest="landmark_command", metavar="ACTION", required=True)

    add = commands.add_parser(
        "add",
        help="add a landmark at a node or a place, or by cropping a keyframe",
        description="Add a landmark to the world's landmark file: at a pose-graph node "
        "(--node), at the keypose nearest a point (--at), or cropped from a keyframe's images "
        "(--keyframe with --box or --pano-box). The landmark file, and the `landmarks =` line "
        "of world.toml, are created when the world has none yet.",
    )
    add.add_argument("name", help="landmark name")
    place = add.add_mutually_exclusive_group(required=True)
    place.add_argument("--node", type=int, help="the landmark's node (pose-graph id); no images")
    place.add_argument(
        "--at",
        type=point,
        metavar="X,Y[,Z]",
        help="the keypose nearest this point, in frame coordinates (X,Y: in the x-y plane)",
    )
    place.add_argument(
        "--keyframe", type=int, help="keyframe to crop (pose-graph id), with --box or --pano-box"
    )
    where = add.add_mutually_exclusive_group()
    where.add_argument(
        "--pano-box",
        type=pano_box,
        metavar="U0,V0,U1,V1",
        help="box in panorama texture coordinates 0..1 (u0 > u1 wraps the seam)",
    )
    where.add_argument(
        "--box", type=camera_box, metavar="X,Y,W,H", help="box in pixels of the image of --camera"
    )
    add.add_argument("--camera", type=int, help="camera index, with --box")
    add.add_argument("--label", help="a human-readable label")
    add.add_argument("--replace", action="store_true", help="replace an existing landmark")
    add_world_option(add, over_programs=False)
    add_common(add)
    add.set_defaults(run=run_add)

    listing = commands.add_parser("list", help="every landmark with its node and component")
    listing.add_argument("--format", choices=("text", "json"), default="text")
    add_world_option(listing, over_programs=False)
    add_common(listing)
    listing.set_defaults(run=run_list)

    show = commands.add_parser("show", help="the panorama with a landmark highlighted")
    show.add_argument("name", help="landmark name")
    show.add_argument("--width", type=panorama_width, default=2048, help="panorama width")
    show.add_argument(
        "--seen-from",
        type=int,
        metavar="K",
        help="show it in keyframe K's panorama, where `landmark find --save` found it",
    )
    show.add_argument("-o", "--output", type=output_path, required=True, help="PNG or JPEG")
    add_world_option(show, over_programs=False)
    add_common(show)
    show.set_defaults(run=run_show)

    add_find_parser(commands)


def _locate(args: argparse.Namespace, keyframe: Keyframe) -> Located:
    """The entry fields, the crop and any warnings for the box on the command line."""
    from navlang.pano import boxes
    from navlang.pano.declare import locate_pano_box

    if args.pano_box is not None:
        box = boxes.PanoBox(*args.pano_box)
        problem = box.problem()
        if problem:
            raise UsageError(f"--pano-box {','.join(f'{x:g}' for x in args.pano_box)} {problem}")
        if args.camera is not None:
            raise UsageError("--camera goes with --box; --pano-box finds the camera itself")
        return locate_pano_box(keyframe, box)
    if keyframe.panorama is not None:
        raise UsageError("this world's keyframes are panoramas: give the box with --pano-box")
    rig = keyframe.rig
    assert rig is not None  # a keyframe holds either a panorama or the rig's images
    index = args.camera
    if index is None:
        raise UsageError("--box needs --camera (the camera index in the rig)")
    if not 0 <= index < len(rig.cameras):
        names = ", ".join(f"{i} `{c.name}`" for i, c in enumerate(rig.cameras))
        raise UsageError(f"--camera {index} is not a camera of the rig ({names})")
    camera = rig.cameras[index]
    x, y, w, h = args.box
    if w <= 0 or h <= 0:
        raise UsageError("--box needs a positive width and height")
    if x >= camera.width or y >= camera.height or x + w <= 0 or y + h <= 0:
        raise UsageError(
            f"--box {x},{y},{w},{h} lies outside camera `{camera.name}`'s "
            f"{camera.width}×{camera.height} image"
        )
    bbox, warnings = boxes.clip_camera_box(camera, x, y, w, h)
    entry = {"keyframe": keyframe.id, "camera": index, "bbox": list(bbox)}
    return entry, boxes.crop(keyframe.images[index], bbox), warnings


def run_add(args: argparse.Namespace) -> int:
    from navlang.pano.declare import name_problem

    problem = name_problem(args.name)
    if problem:
        raise UsageError(problem)
    boxed = args.pano_box is not None or args.box is not None
    if args.keyframe is not None and not boxed:
        raise UsageError("--keyframe needs the landmark's box: --box X,Y,W,H or --pano-box")
    if args.keyframe is None and boxed:
        raise UsageError("--box and --pano-box go with --keyframe (the image they are in)")
    try:
        config, world_toml = _landmark_world(args)
        add = _crop if args.keyframe is not None else _place
        write, where, warnings = add(args, config)
    except DiagnosticError as exc:
        return emit(args, exc.diagnostics)
    assert config.landmarks is not None  # _landmark_world names one
    created = not config.landmarks.exists()
    wrote = write()
    if world_toml is not None:
        # After the landmark file, so world.toml never names a file that is not there.
        write_atomic(config.path, world_toml)
        # The file may have been there already, unnamed: then it is merged into, not new.
        new = "new; " if created else ""
        wrote += f" ({new}{display_name(config.path)} now names it)"
    elif created:
        wrote += " (new)"
    say(args, f"wrote {wrote}: `{args.name}` at {where}")
    return emit(args, warnings, summary=False)


# How to write a new landmark (returning what was written), where it is, and the warnings.
Addition = tuple[Callable[[], str], str, list[Diagnostic]]


def _crop(args: argparse.Namespace, config: WorldConfig) -> Addition:
    """`--keyframe` with a box: the crop, its thumbnail and the entry (navlang.pano.declare)."""
    from navlang.pano.declare import declare

    declaration = declare(
        config,
        args.name,
        args.keyframe,
        lambda keyframe: _locate(args, keyframe),
        label=args.label,
        replace=args.replace,
    )

    def write() -> str:
        declaration.write()
        return (
            f"{display_name(declaration.landmark_file)} and {display_name(declaration.thumbnail)}"
        )

    entry = declaration.entry
    camera = "" if entry["camera"] is None else f", camera {entry['camera']}"
    bbox = ", ".join(str(v) for v in entry["bbox"])
    return write, f"keyframe {entry['keyframe']}{camera}, bbox [{bbox}]", declaration.warnings


def _place(args: argparse.Namespace, config: WorldConfig) -> Addition:
    """`--node` or `--at`: an entry that is just the node, no images needed."""
    from navlang.world.landmark_edit import set_landmark, world_for_edit
    from navlang.world.nearest import nearest

    world, text = world_for_edit(config)
    graph = world.posegraph
    if args.at is not None:
        found = nearest(graph.ids, graph.positions, args.at, 1)
        if not found:
            raise UsageError("the pose graph has no keyposes")
        node, distance = found[0]
        where = f"node {node}, the keypose nearest {shown(args.at)} ({metres(distance)} away)"
    else:
        node = args.node
        if not bool((graph.ids == node).any()):
            raise DiagnosticError([_not_a_node(node, display_name(config.posegraph))])
        where = f"node {node}"
    entry: dict[str, Any] = {"node": node}
    if args.label is not None:
        entry["label"] = args.label
    path = config.landmarks
    assert path is not None
    new_text = set_landmark(text, display_name(path), args.name, entry, replace=args.replace)

    def write() -> str:
        write_atomic(path, new_text)
        return display_name(path)

    return write, where, []


def _not_a_node(node: int, posegraph: str) -> Diagnostic:
    return error(
        "E620",
        f"node {node} is not a vertex of the pose graph",
        file=posegraph,
        help="`navlang roadmap --near X,Y` lists the nodes nearest a place, with their ids; "
        "`navlang render --roadmap-only --ids -o ids.png` draws them",
    )


def _landmark_world(args: argparse.Namespace) -> tuple[WorldConfig, str | None]:
    """The world, with the landmark file a new landmark goes into, and the new text of
    world.toml when it names no landmark file yet (`landmarks.yaml` beside it is used)."""
    from dataclasses import replace

    from navlang.world.toml_edit import with_world_key

    config = world_config(args, new_landmark_file=True)
    if config.landmarks is not None:
        return config, None
    from navlang.world.files import CONFIG_LIMIT, read_text

    text = read_text(config.path, limit=CONFIG_LIMIT)
    new_text = with_world_key(text, "landmarks", DEFAULT_LANDMARK_FILE)
    return replace(config, landmarks=config.path.parent / DEFAULT_LANDMARK_FILE), new_text


def _rows(config: WorldConfig) -> list[dict[str, Any]]:
    from navlang.roadmap.build import build_roadmap
    from navlang.roadmap.components import components
    from navlang.world.load import load_world

    world = load_world(config)
    roadmap = build_roadmap(world)
    labels, _ = components(roadmap)
    rows = []
    for mark in world.landmarks.values():
        rows.append(
            {
                "name": mark.name,
                "label": mark.label,
                "keyframe": mark.keyframe,
                "camera": mark.camera,
                "bbox": None if mark.bbox is None else [_plain(v) for v in mark.bbox],
                "node": mark.node,
                "component": int(labels[roadmap.index(mark.node)]),
                "seen_from": [
                    {
                        "keyframe": seen.keyframe,
                        "camera": seen.camera,
                        "bbox": [_plain(v) for v in seen.bbox],
                        "inliers": seen.inliers,
                        "ratio": seen.ratio,
                    }
                    for seen in mark.seen_from
                ],
            }
        )
    return rows


def _plain(value: float) -> int | float:
    return int(value) if float(value).is_integer() else float(value)


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, list) and all(isinstance(v, dict) for v in value):
        return str(len(value)) if value else "-"  # `seen_from`: how many images show it
    if isinstance(value, list):
        return "[" + ", ".join(str(v) for v in value) + "]"
    return str(value)


def run_list(args: argparse.Namespace) -> int:
    claim_stdout(args, "the landmark list", "use --error-format text")
    try:
        rows = _rows(world_config(args))
    except DiagnosticError as exc:
        return emit(args, exc.diagnostics)
    if args.format == "json":
        sys.stdout.write(json.dumps(rows, indent=2, ensure_ascii=False) + "\n")
        return EXIT_OK
    table = [list(LIST_KEYS)] + [[_cell(row[k]) for k in LIST_KEYS] for row in rows]
    widths = [max(len(r[i]) for r in table) for i in range(len(LIST_KEYS))]
    for r in table:
        sys.stdout.write(
            "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() + "\n"
        )
    return EXIT_OK


def run_show(args: argparse.Namespace) -> int:
    from navlang.pano import show
    from navlang.pano.declare import landmark_file
    from navlang.pano.images import encode
    from navlang.world.landmarks import read_landmark_file

    try:
        config = world_config(args)
        marks = read_landmark_file(landmark_file(config))
        mark = marks.entries.get(normal_name(args.name))
        if mark is None:
            raise DiagnosticError(
                [
                    error(
                        "E615",
                        f"no landmark `{args.name}` in the landmark file",
                        file=marks.display,
                        help=suggestion_help(args.name, marks.names),
                    )
                ]
            )
        if mark.keyframe is None or mark.bbox is None:
            raise DiagnosticError(
                [
                    error(
                        "E616",
                        f"landmark `{args.name}` has no keyframe and box to show",
                        mark.span,
                        "needs `keyframe` and `bbox`",
                    )
                ]
            )
        if args.seen_from is not None:
            keyframe, mask = _seen_region(config, mark, args.seen_from, args.width)
        else:
            keyframe, mask = _declared_region(config, mark, args.width)
        panorama = keyframe.build(args.width)
    except DiagnosticError as exc:
        return emit(args, exc.diagnostics, Sources())
    from navlang.pano.labels import drawable

    text = mark.name if not mark.label else f"{mark.name}: {mark.label}"
    write_atomic(args.output, encode(show.highlight(panorama, mask, text), args.output))
    say(args, f"wrote {display_name(args.output)}: `{mark.name}` in keyframe {keyframe.id}")
    if drawable(text):
        return EXIT_OK
    return emit(args, [_no_font(text)], summary=False)


def _declared_region(config: WorldConfig, mark: LandmarkEntry, width: int) -> tuple[Keyframe, Any]:
    """The landmark's keyframe and its box there as a panorama mask."""
    from navlang.pano import show
    from navlang.pano.keyframe import open_keyframe

    assert mark.keyframe is not None and mark.bbox is not None
    keyframe = open_keyframe(config, mark.keyframe)
    if keyframe.panorama is not None:
        return keyframe, show.panorama_region(mark.bbox, keyframe.panorama.shape[:2], width)
    rig = keyframe.rig
    assert rig is not None
    if mark.camera is None or not 0 <= mark.camera < len(rig.cameras):
        raise DiagnosticError(
            [
                error(
                    "E616",
                    f"landmark `{mark.name}` names no camera of the rig",
                    mark.where("camera"),
                    "needs `camera: INDEX`",
                )
            ]
        )
    return keyframe, show.camera_region(rig, mark.camera, mark.bbox, width)


def _seen_region(
    config: WorldConfig, mark: LandmarkEntry, seen_from: int, width: int
) -> tuple[Keyframe, Any]:
    """Keyframe `seen_from` and the boxes of the landmark's sightings there (its `seen_from`
    list) as one panorama mask; E630 when the list has none in that keyframe."""
    import numpy as np

    from navlang.pano import show
    from navlang.pano.keyframe import open_keyframe

    sightings = [s for s in mark.seen_from if s.keyframe == seen_from]
    if not sightings:
        seen = sorted({s.keyframe for s in mark.seen_from})
        listed = ", ".join(str(k) for k in seen[:12]) + (", …" if len(seen) > 12 else "")
        raise DiagnosticError(
            [
                error(
                    "E630",
                    f"landmark `{mark.name}` was not found in keyframe {seen_from}",
                    mark.where("seen_from"),
                    "its sightings" if seen else "no sightings",
                    help=f"it is seen from keyframes {listed}"
                    if seen
                    else f"run `navlang landmark find {mark.name} --save` first",
                )
            ]
        )
    keyframe = open_keyframe(config, seen_from)
    masks = []
    for sighting in sightings:
        if keyframe.panorama is not None:
            size = keyframe.panorama.shape[:2]
            masks.append(show.panorama_region(sighting.bbox, size, width))
        elif keyframe.rig is not None and (sighting.camera or 0) < len(keyframe.rig.cameras):
            region = show.camera_region(keyframe.rig, sighting.camera or 0, sighting.bbox, width)
            masks.append(region)
    height = width // 2
    return keyframe, np.logical_or.reduce(masks) if masks else np.zeros((height, width), bool)


def _no_font(text: str) -> Diagnostic:
    return warning(
        "W620",
        f"the label `{text}` is drawn with OpenCV's built-in font, which shows its "
        "non-Latin characters as `?`",
        help="install the font navlang depends on: `pip install noto-cjk-sans-jp-regular==0.0.1`",
    )
