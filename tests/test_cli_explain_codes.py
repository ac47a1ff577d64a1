"""`navlang explain CODE`: a diagnostic code's entry of docs/errors.md, from the registry."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from navlang.cli import main
from navlang.codes import all_codes


@pytest.mark.parametrize("code", sorted(all_codes()))
def test_every_code_explains_itself(code: str, capsys: pytest.CaptureFixture[str]) -> None:
    area, doc = all_codes()[code]
    assert main(["explain", code, "--format", "json"]) == 0
    entry = json.loads(capsys.readouterr().out)
    assert (entry["code"], entry["area"], entry["title"]) == (code, area, doc.title)
    assert entry["explanation"] == doc.explanation.strip()
    assert main(["explain", code.lower()]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"{code}: {doc.title} ({area})\n\n")
    assert " ".join(text.split()).find(" ".join(doc.explanation.split())) > 0
    assert all(len(line) <= 88 for line in text.split("Example:")[0].splitlines())


def test_an_unknown_code_names_its_neighbours(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["explain", "E209"]) == 2
    assert capsys.readouterr().err == (
        "navlang: error: navlang has no diagnostic code E209; the E2xx codes are E201, E210\n"
    )
    assert main(["explain", "W999"]) == 2
    assert "see docs/errors.md" in capsys.readouterr().err


def test_a_file_of_that_name_is_still_a_program(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("E201").write_text("start at door\ngo to\n", encoding="utf-8")
    assert main(["explain", "E201"]) == 1  # compiled, and its syntax error reported
    assert "error[E001]" in capsys.readouterr().err
