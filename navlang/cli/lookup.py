"""`navlang roadmap --near X,Y[,Z] [-n K]` and `navlang roadmap --corners`: node ids for a
user who has coordinates, not pose-graph ids (`navlang.roadmap.lookup`)."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING, Any

from navlang.cli.common import UsageError, positive_int
from navlang.cli.places import point, shown

if TYPE_CHECKING:
    from navlang.roadmap.lookup import Place
    from navlang.roadmap.model import Roadmap
    from navlang.world.model import World


def add_lookup_options(parser: argparse.ArgumentParser) -> None:
    which = parser.add_mutually_exclusive_group()
    which.add_argument(
        "--near",
        type=point,
        metavar="X,Y[,Z]",
        help="list the nodes nearest this point (frame coordinates; X,Y: in the x-y plane) "
        "with distance, degree and component, instead of the report",
    )
    which.add_argument(
        "--corners",
        action="store_true",
        help="list the nodes where the driven path turns by more than 45° (the places for "
        "`left at` / `right at`), instead of the report",
    )
    parser.add_argument(
        "-n",
        dest="near_count",
        type=positive_int,
        default=5,
        metavar="K",
        help="how many nodes --near lists (default: 5)",
    )


def check_lookup_options(args: argparse.Namespace) -> None:
    """A listing replaces the report: an `--export` beside it would be silently skipped."""
    if (args.near is not None or args.corners) and args.export:
        which = "--near" if args.near is not None else "--corners"
        raise UsageError(f"{which} lists nodes instead of the report; run --export on its own")


def lookup_listing(args: argparse.Namespace, roadmap: Roadmap, world: World) -> str | None:
    """The listing `--near` or `--corners` asked for (text or JSON), else None."""
    from navlang.roadmap.lookup import MIN_TURN, corners, near

    if args.near is not None:
        places = near(roadmap, args.near, args.near_count)
        title = f"nodes nearest {shown(args.near)}"
    elif args.corners:
        places = corners(roadmap, world.up)
        title = f"corners (the driven path turns by more than {MIN_TURN:g}°)"
    else:
        return None
    if args.report_format == "json":
        return json.dumps([_json(p) for p in places], indent=2, allow_nan=False) + "\n"
    return _text(title, places)


def _json(place: Place) -> dict[str, Any]:
    row: dict[str, Any] = {"node": place.node, "position": [round(v, 3) for v in place.position]}
    if place.distance is not None:
        row["distance"] = round(place.distance, 3)
    if place.turn is not None:
        row["turn"] = round(place.turn, 1)
        row["side"] = "left" if place.turn > 0 else "right"
    row["degree"] = place.degree
    row["component"] = place.component
    return row


def _text(title: str, places: list[Place]) -> str:
    if not places:
        return f"{title}: none\n"
    header = ["node"]
    header += ["distance"] if places[0].distance is not None else ["turn"]
    header += ["x", "y", "z", "degree", "component"]
    rows = [header]
    for p in places:
        if p.distance is not None:
            measure = f"{p.distance:.2f} m"
        else:
            assert p.turn is not None
            measure = f"{abs(p.turn):.1f}° {'left' if p.turn > 0 else 'right'}"
        where = [f"{v:.2f}" for v in p.position]
        rows.append([str(p.node), measure, *where, str(p.degree), str(p.component)])
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]
    return f"{title}:\n" + "\n".join(lines) + "\n"
