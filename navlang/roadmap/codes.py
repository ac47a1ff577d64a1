"""Diagnostic codes of the roadmap (E4xx/W4xx)."""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E401": CodeDoc(
        "inconsistent pose-graph arrays",
        "The roadmap is built from the pose graph's vertex ids, positions and edges. The world "
        "loader rejects bad pose graphs first, so this is only seen when the roadmap is built "
        "from arrays directly: a repeated vertex id, a position that is not finite, positions "
        "of the wrong shape, or an edge to a vertex that does not exist.",
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 1 0 0   # vertex id 0 twice",
    ),
}
