"""Every diagnostic code of every stage, gathered for `docs/errors.md` and `navlang explain`.

Each package registers its own codes in its `codes.py`; this module only collects them, so the
front end never has to import the world or roadmap packages to know its own codes.
"""

from __future__ import annotations

import importlib

from navlang.diagnostics import CodeDoc

REGISTRIES = (
    ("Language", "navlang.lang.codes"),
    ("World files", "navlang.world.codes"),
    ("Roadmap", "navlang.roadmap.codes"),
    ("Compiling paths", "navlang.compile.codes"),
    ("Golden tests (`navlang test`, the pytest plugin)", "navlang.goldens.codes"),
    ("Panorama and landmark tools", "navlang.pano.codes"),
    ("Command line", "navlang.cli.codes"),
)


def all_codes() -> dict[str, tuple[str, CodeDoc]]:
    """Code -> (area, doc). A code registered twice is a bug in navlang, caught by the tests."""
    gathered: dict[str, tuple[str, CodeDoc]] = {}
    for area, module in REGISTRIES:
        for code, doc in importlib.import_module(module).CODES.items():
            gathered.setdefault(code, (area, doc))
    return dict(sorted(gathered.items()))


def errors_markdown() -> str:
    """The text of `docs/errors.md`."""
    out = [
        "# Diagnostic codes",
        "",
        "Every diagnostic navlang prints has a stable code. `E` codes are errors (exit code 1,",
        "or 2 for the command line's own E90x), `W` codes are warnings (exit code 0). This page",
        "is generated from the code registries in `navlang/*/codes.py` (`pytest",
        "--update-goldens` rewrites it; a test keeps it current); `navlang explain CODE` prints",
        "one entry.",
        "",
    ]
    area_now = None
    for code, (area, doc) in all_codes().items():
        if area != area_now:
            out += [f"## {area}", ""]
            area_now = area
        out += [f"### {code}: {doc.title}", "", doc.explanation.strip(), ""]
        if doc.example.strip():
            out += ["Example:", "", "```", doc.example.strip("\n"), "```", ""]
    return "\n".join(out).rstrip("\n") + "\n"
