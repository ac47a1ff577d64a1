"""`navlang world generate office|garage DIR [--seed S] [--keyframes all|IDS]`:
write a complete sample world folder (see `navlang.samples`)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any, Literal

from navlang.cli.common import EXIT_OK, UsageError, add_common, say
from navlang.files import write_atomic

KINDS = ("office", "garage")


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("world", help="make sample worlds")
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    generate = actions.add_parser(
        "generate",
        help="generate a sample world (pose graph, map, rig, keyframes, landmarks)",
        description="Generate a deterministic sample world: the same seed gives the same bytes.",
    )
    generate.add_argument("kind", choices=KINDS, help="which floor plan")
    generate.add_argument("directory", type=Path, help="folder to write the world into")
    generate.add_argument("--seed", type=int, default=1, help="noise and texture seed (default 1)")
    generate.add_argument(
        "--keyframes",
        default="",
        metavar="all|IDS",
        help="render more keyframes than those landmarks use (always rendered): `all`, or "
        "comma-separated keypose ids",
    )
    generate.add_argument(
        "--force",
        action="store_true",
        help="overwrite files in DIR whose contents differ from the sample's (they are lost)",
    )
    add_common(generate)
    generate.set_defaults(run=run_generate)


def _keyframes(text: str) -> Literal["all"] | list[int]:
    if text == "all":
        return "all"
    try:
        return sorted({int(part) for part in text.split(",") if part.strip()})
    except ValueError:
        raise UsageError(
            f"--keyframes takes `all` or keypose ids like `3,17`, not `{text}`"
        ) from None


def run_generate(args: argparse.Namespace) -> int:
    from navlang.samples.generate import generate

    if args.seed < 0:
        raise UsageError(f"--seed must be a non-negative integer, not {args.seed}")
    keyframes = _keyframes(args.keyframes)
    try:
        files = generate(args.kind, args.seed, keyframes)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if not args.force:
        _refuse_edited(args.directory, files)
    for relative, data in files.items():
        write_atomic(args.directory / relative, data, parents=True)
    say(args, f"wrote {len(files)} files of the {args.kind} world to {args.directory}")
    return EXIT_OK


def _refuse_edited(directory: Path, files: dict[str, bytes]) -> None:
    """A usage error, before anything is written, when the world would overwrite a file the
    user has (an edited landmark file, say); files already equal to the sample's are fine."""
    from navlang.files import ReadError, read_regular

    changed = []
    for relative, data in files.items():
        path = directory / relative
        if not os.path.lexists(path):
            continue
        try:
            same = read_regular(path, len(data)) == data
        except ReadError:
            same = False
        if not same:
            changed.append(relative)
    if changed:
        more = f" and {len(changed) - 5} more" if len(changed) > 5 else ""
        raise UsageError(
            f"{directory} already has files the {len(files)}-file sample world would "
            f"overwrite: {', '.join(changed[:5])}{more}; give --force to overwrite them, or "
            "choose an empty folder"
        )
