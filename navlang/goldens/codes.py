"""Diagnostic codes of golden tests, `navlang test` and the pytest plugin (E09x)."""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E090": CodeDoc(
        "expected file is not UTF-8 text",
        "An expected file (`X.path.json` or `X.stderr`) holds text in UTF-8, as `navlang test "
        "--bless` writes it. A file in another encoding cannot be compared; that program's test "
        "fails with this error and the other programs are still tested. Rewrite the file with "
        "`navlang test --bless X.nav`.",
        "printf '\\377' > mcs1.path.json && navlang test mcs1.nav",
    ),
    "E091": CodeDoc(
        "expected file cannot be read",
        "What stands at an expected file's name beside a program is a folder, a FIFO or another "
        "non-regular file, or the file cannot be opened (no read permission, a broken link). "
        "That program's test fails; remove or fix what stands at the "
        "expected file's name, then `navlang test --bless X.nav` writes it.",
        "mkdir mcs1.path.json && navlang test mcs1.nav",
    ),
    "E092": CodeDoc(
        "program has no expected file",
        "A program named on the command line (or on pytest's) has neither `X.path.json` nor "
        "`X.stderr` beside it, so there is nothing to test it against. Programs found in a "
        "folder without an expected file are counted in the summary instead. `navlang test "
        "--bless X.nav` writes its first expected file from the current output.",
        "navlang test new.nav   # no new.path.json or new.stderr beside it",
    ),
    "E093": CodeDoc(
        "program cannot be read",
        "A program found by `navlang test` or the pytest plugin could not be opened (no read "
        "permission, a broken link, removed while the tests ran). Its test fails; the other "
        "programs are still tested.",
        "chmod 000 mcs1.nav && navlang test .",
    ),
}
