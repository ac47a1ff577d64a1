"""Diagnostic codes of path generation: executing the motion-command graph (E5xx/W5xx)."""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E501": CodeDoc(
        "no path: the landmarks are in different parts of the roadmap",
        "The roadmap has no route at all between where the robot is and the landmark, even "
        "without any `avoid`, `left at` or `right at` edits: the two nodes lie in different "
        "connected components. The notes give the size of each component. Raise `[roadmap] k` "
        "or `radius` in `world.toml`, or attach the landmark to another node.",
        "start at door\ngo to island   # `island` is on a part of the roadmap no edge reaches",
    ),
    "E502": CodeDoc(
        "no path: the edits before this command cut every route",
        "A route exists on the roadmap, but the edges blocked for this search (by the pending "
        "`avoid`, `left at` and `right at` commands and the enclosing `avoid ... < >` blocks) "
        "cut all of them. The secondary labels point at the edits that cut it.",
        "start at door\navoid hall within 3 m\ngo to exit   # every way to `exit` passes the hall",
    ),
    "E503": CodeDoc(
        "turn not possible at the landmark",
        "`left at L` keeps the roadmap edges leaving L whose turn angle (counter-clockwise "
        "about the world's up vector, from the robot's heading) is between `[turns] min_angle` "
        "and `max_angle`; `right at` the mirror range. No edge at L is in that range. The notes "
        "list every exit with its angle.",
        "start at door\ngo to corner\nright at corner   # the corridor only goes left\ngo to exit",
    ),
    "E504": CodeDoc(
        "turn requested away from its landmark",
        "`left at L` and `right at L` pick the exit taken at L, so the robot must be at L "
        "when the turn is given. Add `go to L` before the turn.",
        "start at door\nleft at corner   # the robot is at `door`, not at `corner`",
    ),
    "E505": CodeDoc(
        "turn without a heading",
        "A turn is relative to the direction the robot arrived from: its last non-zero move. "
        "Right after `start at` (or when every move so far has zero length) there is none.",
        "start at corner\nleft at corner",
    ),
    "E506": CodeDoc(
        "the robot stands inside the area it is told to avoid",
        "An `avoid L within R m` blocks every edge touching the nodes within R metres of L. "
        "The robot is already on one of those nodes, so the next search could not leave it.",
        "start at door\navoid door\ngo to exit",
    ),
    "E507": CodeDoc(
        "the search starts or ends inside an avoided area",
        "The landmark of a `go to` / `stop at` (or the position a search inside an "
        "`avoid ... < >` block starts from) is one of the avoided nodes, so no route can "
        "reach it while the avoid holds.",
        "start at door\navoid exit within 2 m\ngo to exit",
    ),
    "E508": CodeDoc(
        "the program does not terminate within the step budget",
        "Executing the motion-command graph ran more commands than `--max-steps` allows "
        "(default 100000), or walked that many structural nodes without running a command. "
        "A graph written by hand (`--graph`) may loop forever; raise `--max-steps` if the "
        "program is merely long.",
        "a `--graph` file whose edges form a cycle without a visit-count condition",
    ),
    "E509": CodeDoc(
        "invalid motion command sequence",
        "More than one transition out of a motion command is true at once (the paper's "
        '"invalid motion command sequence"): the next command is ambiguous. The labels name '
        "the node and the conditions of the edges that hold.",
        "a `--graph` file with two unconditional edges out of one node",
    ),
    "E510": CodeDoc(
        "landmark not in the world",
        "A command names a landmark the world's landmark file does not define (this happens "
        "with `--graph` input, which skips the front end's name check).",
        "go to pilar   # the landmark file defines `pillar`",
    ),
    "E511": CodeDoc(
        "command before `start at`",
        "A search or edit needs the robot's position, which only `start at` (or `--from`) gives.",
        "go to door\nstart at exit",
    ),
    "E512": CodeDoc(
        "nothing to drive",
        "The program ran to its end without a `start at`, so there is no path to write.",
        "avoid door",
    ),
    "E513": CodeDoc(
        "malformed motion-command graph",
        "The graph refers to a node it does not have, closes an `avoid` scope that is not "
        "open, or cycles back into an `avoid` scope that is still open. A graph produced by "
        "`navlang graph` never does this; a hand-edited one may.",
        'an edge with "target": 99 in a graph with five nodes',
    ),
    "E514": CodeDoc(
        "no world for the program",
        "Compiling needs the world the program runs in: `world.toml` is looked for in the "
        "program's folder and then its parents. None was found; give one with `--world`.",
        "navlang compile /tmp/lost.nav   # no world.toml in /tmp or above",
    ),
    "E515": CodeDoc(
        "the path is longer than the waypoint budget",
        "The path would have more waypoints than `--max-waypoints` allows (default 100000, "
        "about 100 km at the usual 1 m spacing of keyposes). The step budget counts commands, "
        "not their length, so a long loop of long searches can stay within it and still ask "
        "for a path file of hundreds of megabytes; this stops it at the search that passes "
        "the limit, with the loop iteration it was in.",
        "start at door\nloop 49999 < go to pillar; go to exit >",
    ),
    "W520": CodeDoc(
        "the waypoints file is not in the `map` frame",
        "The RViz Nav2 panel reads every pose of a waypoints file (`--format nav2-yaml`) in "
        "the `map` frame, whatever the file says. The world's `frame` is another one, so the "
        "robot would drive the path shifted by the transform between the two. The file is "
        'still written (its header comment names the frame); set `frame = "map"` with a '
        "`map_from_world` into the map frame to make the warning go away.",
        '[world]\nframe = "odom"',
    ),
    "W521": CodeDoc(
        "the path drives through an obstacle",
        "A step of the path follows a pose-graph edge whose straight line crosses blocked "
        "cells of the map. The roadmap keeps pose-graph edges through obstacles, because the "
        "robot drove them, but many of them usually mean the pose graph and the map are not "
        "aligned (or the map changed since), and the path then drives through a wall. The "
        "warning names the statement, the edge's vertex ids, the first blocked cell in the "
        "direction the statement drives the edge (both, when it drives it both ways) and how "
        "many cells it crosses. Set `drop_pose_edges_through_obstacles = true` in "
        "`[roadmap]` to plan around such edges instead.",
        "start at desk\ngo to door   # over edge 1 - 2, which the map shows through a wall",
    ),
    "W501": CodeDoc(
        "the robot is already at the landmark",
        "A `go to L` or `stop at L` runs while the robot stands on L's node: the segment "
        "has zero length. It is kept (the command still counts as a visit), but it is "
        "probably not what was meant.",
        "start at door\ngo to door",
    ),
    "E530": CodeDoc(
        "unknown action",
        "A `do ACTION` in a motion-command graph (`navlang compile --graph`) names an action "
        "that the world's `world.toml` does not declare. Programs get E210 from the front end "
        "instead, before anything is compiled.",
        "start at door\ndo foto",
    ),
    "E531": CodeDoc(
        "over the time budget",
        "The program's estimated duration (docs/language.md: Time) is longer than its "
        "`budget`. The notes name the three largest contributors: the statement, the loop "
        "iteration and its seconds, so you know what to shorten.",
        "budget 10 s\nstart at door\nwait 1 min\ngo to pillar",
    ),
    "E532": CodeDoc(
        "no order of a `visit` reaches every landmark",
        "Some landmark of `visit a, b, c` cannot be reached from the robot's position or from "
        "another listed landmark under the avoids in force, so no order visits them all. The "
        "notes name the legs without a route.",
        "start at sign\navoid exit\nvisit sign, exit   # the first leg that moves ends at `exit`",
    ),
    "E533": CodeDoc(
        "the program's duration is too large to be a number",
        "The estimated duration (docs/language.md: Time) adds up past the largest number a "
        "path file or an Open-RMF task can hold: waits that are each a valid number add up to "
        "infinity, or `[robot] speed` is so small that one move takes forever. The error "
        "points at the statement where the running total overflows.",
        "start at door\ngo to pillar   (with `speed = 1e-310` under [robot] in world.toml)",
    ),
    "W530": CodeDoc(
        "the output format drops actions",
        "`nav2-yaml` and `ros-path` hold poses only: the `wait` and `do` of the program are "
        "not in the file. The warning names each dropped action; use `--format json`, `csv` "
        "or `rmf-task` to keep them.",
        "start at door\ndo photo   (compiled with --format nav2-yaml)",
    ),
}
