"""`navlang pano build|view`: a keyframe's spherical panorama, and looking around in it."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from navlang.cli.common import EXIT_OK, UsageError, add_common, emit, output_file, say
from navlang.cli.worlds import add_world_option, world_near
from navlang.diagnostics import DiagnosticError
from navlang.files import write_atomic
from navlang.world.settings import WorldConfig

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
# Beyond these the tables and temporaries need gigabytes.
MAX_PANORAMA_WIDTH = 8192
MAX_VIEW_SIDE = 4096


def world_config(args: argparse.Namespace, *, new_landmark_file: bool = False) -> WorldConfig:
    """`--world` (a world.toml or its folder), else the nearest world.toml from the current
    folder upward. Raises DiagnosticError for a bad world.toml, UsageError when none exists.
    `new_landmark_file`: see `navlang.world.config.load_config`."""
    from navlang.world.config import load_config

    found = world_near(args.world, Path("."))
    if found is None:
        raise UsageError("no world.toml here or in any parent folder (pass --world)")
    return load_config(found, new_landmark_file=new_landmark_file)


def output_path(text: str) -> Path:
    path = Path(text)
    if path.suffix.lower() not in IMAGE_SUFFIXES:
        raise argparse.ArgumentTypeError(f"{text}: the output must be a .png or .jpg file")
    try:
        return output_file(text)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def panorama_width(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text}: not an integer") from None
    if value < 8 or value % 2 or value > MAX_PANORAMA_WIDTH:
        raise argparse.ArgumentTypeError(
            f"{text}: the width must be an even number from 8 to {MAX_PANORAMA_WIDTH}"
        )
    return value


def view_size(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text}: expected WIDTHxHEIGHT, e.g. 960x600") from None
    if not (0 < width <= MAX_VIEW_SIDE and 0 < height <= MAX_VIEW_SIDE):
        raise argparse.ArgumentTypeError(f"{text}: sizes lie in 1..{MAX_VIEW_SIDE}")
    return width, height


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    pano = subparsers.add_parser("pano", help="build and look around a keyframe's panorama")
    commands = pano.add_subparsers(dest="pano_command", metavar="ACTION", required=True)

    build = commands.add_parser("build", help="the equirectangular panorama of a keyframe")
    build.add_argument("--keyframe", type=int, required=True, help="keyframe (pose-graph id)")
    build.add_argument(
        "--width",
        type=panorama_width,
        default=2048,
        help="panorama width in pixels; the height is half (default 2048)",
    )
    build.add_argument(
        "--blend",
        action="store_true",
        help="feather the seams between cameras instead of a hard cut",
    )
    build.add_argument("-o", "--output", type=output_path, required=True, help="PNG or JPEG")
    add_world_option(build, over_programs=False)
    add_common(build)
    build.set_defaults(run=run_build)

    view = commands.add_parser("view", help="a rectilinear view looking one way")
    source = view.add_mutually_exclusive_group(required=True)
    source.add_argument("--keyframe", type=int, help="look straight from the keyframe's images")
    source.add_argument("--pano", type=Path, help="look around a built panorama image")
    view.add_argument(
        "--yaw", type=float, default=0.0, help="degrees right of camera 0's axis (default 0)"
    )
    view.add_argument("--pitch", type=float, default=0.0, help="degrees up (default 0)")
    view.add_argument(
        "--fov",
        type=float,
        default=90.0,
        help="horizontal field of view in degrees, below 180 (default 90)",
    )
    view.add_argument("--size", type=view_size, default=(960, 600), help="WIDTHxHEIGHT")
    view.add_argument("--blend", action="store_true", help="feather seams between cameras")
    view.add_argument("-o", "--output", type=output_path, required=True, help="PNG or JPEG")
    add_world_option(view, over_programs=False)
    add_common(view)
    view.set_defaults(run=run_view)


def run_build(args: argparse.Namespace) -> int:
    from navlang.pano.images import encode
    from navlang.pano.keyframe import open_keyframe

    try:
        keyframe = open_keyframe(world_config(args), args.keyframe)
        panorama = keyframe.build(args.width, blend=args.blend)
    except DiagnosticError as exc:
        return emit(args, exc.diagnostics)
    write_atomic(args.output, encode(panorama, args.output))
    height, width = panorama.shape[:2]
    say(args, f"wrote {args.output.as_posix()}: keyframe {args.keyframe}, {width}×{height}")
    return EXIT_OK


def run_view(args: argparse.Namespace) -> int:
    from navlang.pano.images import encode, read_image
    from navlang.pano.keyframe import open_keyframe
    from navlang.pano.view import sample_panorama, view_directions

    if not 0.0 < args.fov < 180.0:
        raise UsageError(
            f"--fov {args.fov:g}: the field of view must lie between 0 and 180 degrees"
        )
    if not math.isfinite(args.yaw):
        raise UsageError(f"--yaw {args.yaw:g}: the yaw must be a finite number of degrees")
    if not -90.0 <= args.pitch <= 90.0:
        raise UsageError("--pitch must lie in -90..90 degrees")
    width, height = args.size
    directions = view_directions(args.yaw, args.pitch, args.fov, width, height)
    try:
        if args.pano is not None:
            if not args.pano.is_file():
                raise UsageError(f"no such file: {args.pano}")
            image = sample_panorama(read_image(args.pano), directions)
        else:
            keyframe = open_keyframe(world_config(args), args.keyframe)
            image = keyframe.look(directions, blend=args.blend)
    except DiagnosticError as exc:
        return emit(args, exc.diagnostics)
    write_atomic(args.output, encode(image, args.output))
    origin = f"keyframe {args.keyframe}" if args.pano is None else args.pano.as_posix()
    say(
        args,
        f"wrote {args.output.as_posix()}: {origin}, looking {args.yaw:g}° right, "
        f"{args.pitch:g}° up, {args.fov:g}° wide, {width}×{height}",
    )
    return EXIT_OK
