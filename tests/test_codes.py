"""Every code the package emits is registered once and explained in docs/errors.md."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

from navlang.codes import REGISTRIES, all_codes, errors_markdown

ROOT = Path(__file__).resolve().parent.parent

CODE_LITERAL = re.compile(r"""["']([EW]\d{3})["']""")


def test_docs_errors_is_current(golden) -> None:
    golden.check(ROOT / "docs" / "errors.md", errors_markdown())


def test_no_code_registered_twice() -> None:
    seen: dict[str, str] = {}
    for _, module in REGISTRIES:
        for code in importlib.import_module(module).CODES:
            assert code not in seen, f"{code} registered in {module} and {seen[code]}"
            seen[code] = module


def test_every_emitted_code_is_registered() -> None:
    registered = set(all_codes())
    missing = {}
    for path in sorted((ROOT / "navlang").rglob("*.py")):
        if path.name == "codes.py":
            continue
        for code in CODE_LITERAL.findall(path.read_text(encoding="utf-8")):
            if code not in registered:
                missing.setdefault(code, str(path.relative_to(ROOT)))
    assert not missing, f"codes used but not registered: {missing}"


def test_every_code_has_an_explanation() -> None:
    for code, (_, doc) in all_codes().items():
        assert doc.title and doc.explanation.strip(), code
        assert code[0] in "EW" and code[1:].isdigit(), code
