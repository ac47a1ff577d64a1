"""Every diagnostic code the language front end emits (docs/errors.md is generated from this).

Ranges: `E0xx` reading, syntax, limits and graph files; `E1xx`/`W1xx` program structure;
`E2xx` landmark names.
"""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E001": CodeDoc(
        "syntax error",
        "The parser expected something else at this point of a statement. The message says what "
        "it expected after which words; the statement is skipped and checking goes on at the next "
        "`;`, line end or `>`, so every bad statement is reported in one run.",
        "go to\n",
    ),
    "E002": CodeDoc(
        "unclosed `<`",
        "A block opened by `loop N <` or `avoid L <` has no matching `>` before the end of the "
        "file. The diagnostic points at the `<` that is never closed.",
        "start at door\nloop 2 < go to pillar\n",
    ),
    "E003": CodeDoc(
        "unmatched `>`",
        "A `>` closes a block, but no block is open at this point.",
        "start at door\ngo to pillar >\n",
    ),
    "E004": CodeDoc(
        "unexpected character",
        "The text contains a character that cannot start any word of the language. Landmark "
        "names with characters other than letters, digits, `_` and `-` must be written in double "
        "quotes.",
        "start at café\n",
    ),
    "E005": CodeDoc(
        "unclosed quote",
        'A quoted landmark name has no closing `"` on the same line. Quoted names cannot span '
        "lines.",
        'go to "loading bay\n',
    ),
    "E006": CodeDoc(
        "empty landmark name",
        'A quoted landmark name must contain at least one character: `""` names nothing.',
        'go to ""\n',
    ),
    "E009": CodeDoc(
        "too many syntax errors",
        "After 100 syntax errors in one file the parser stops reporting more; fix the first "
        "ones and run again.",
        "$\n" * 3,
    ),
    "E010": CodeDoc(
        "not UTF-8",
        "Program files must be UTF-8 text. The diagnostic names the line of the first byte that "
        "is not valid UTF-8.",
        "go to caf\\xe9   (the byte 0xE9 alone)\n",
    ),
    "E011": CodeDoc(
        "NUL byte",
        "Program files are text and cannot contain NUL (zero) bytes; the file is probably "
        "binary or saved in UTF-16.",
        "go to door\\x00\n",
    ),
    "E020": CodeDoc(
        "program too large",
        "A program file may hold at most 4 MB (the limit is checked before the file is read). "
        "Split very long programs, or generate loops instead of repeating statements.",
        "(a 5 MB .nav file)\n",
    ),
    "E060": CodeDoc(
        "input path is not a regular file",
        "A program is read only from a regular file (a symlink to one is fine). A folder, a "
        "FIFO, a device or a symlink loop is refused before anything is read, so a program path "
        "typed wrongly cannot hang the command or read without end. The message says what the "
        "path is.",
        "mkfifo pipe.nav && navlang check pipe.nav\n",
    ),
    "E021": CodeDoc(
        "blocks nested too deeply",
        "Blocks (`loop N < ... >`, `avoid L < ... >`) may nest at most 200 levels deep. The "
        "diagnostic points at the first `<` beyond the limit.",
        "loop 2 < loop 2 < ... (201 levels) ... > >\n",
    ),
    "E022": CodeDoc(
        "too many executed commands",
        "Counted without running the program, it would execute more commands than the limit "
        "(100000 by default, `--max-steps` changes it). Every search or edit command (`go to`, "
        "`avoid`, `left at`, ...) counts once each time it runs, as when the program is "
        "compiled; so `loop N` costs N times its body. The diagnostic names the innermost loop "
        "that is over the limit by itself.",
        "start at door\nloop 1000000000 < go to pillar >\n",
    ),
    "E040": CodeDoc(
        "motion-command graph file is not valid JSON",
        "A `navlang.graph/2` (or `/1`) file could not be read as JSON; the diagnostic shows "
        "where the JSON syntax breaks.",
        '{"format": "navlang.graph/2",\n',
    ),
    "E041": CodeDoc(
        "invalid motion-command graph",
        "A `navlang.graph/2` (or `/1`) file is JSON but does not describe a valid graph: a "
        "field is missing or has the wrong type, a kind or operator is unknown, or an edge, "
        "condition or loop list names a node that does not exist. The message names the field.",
        '{"format": "navlang.graph/2", "program": "a.nav", "entry": 3, "nodes": [], "edges": []}\n',
    ),
    "E042": CodeDoc(
        "unsupported motion-command graph format",
        "The file's `format` field is neither `navlang.graph/2` nor `navlang.graph/1`, the "
        "versions this navlang reads.",
        '{"format": "navlang.graph/9", ...}\n',
    ),
    "E050": CodeDoc(
        "file is not formatted",
        "Reported by `navlang fmt --check`: formatting the file would change it. The diagnostic "
        "points at the first line that differs; run `navlang fmt FILE` to rewrite it.",
        "start at door;go to pillar\n",
    ),
    "E100": CodeDoc(
        "empty program",
        "The program has no statements (only blank lines or comments). A program needs at least "
        "`start at L`.",
        "# nothing yet\n",
    ),
    "E101": CodeDoc(
        "program does not begin with `start at`",
        "The first statement of a program must be `start at L`: it says where the robot is "
        "when the program starts, and every later move is planned from there.",
        "go to pillar\nstop at door\n",
    ),
    "E102": CodeDoc(
        "`start at` after the beginning",
        "`start at` may appear only once, as the first statement. A second one (at the top "
        "level or inside a block) would teleport the robot; use `go to` to move it.",
        "start at door\ngo to pillar\nstart at exit\n",
    ),
    "E103": CodeDoc(
        "statement after `stop at`",
        "`stop at L` ends the program, so it must be the last statement; anything after it "
        "would never run.",
        "start at door\nstop at exit\ngo to pillar\n",
    ),
    "E104": CodeDoc(
        "`stop at` inside a block",
        "`stop at` ends the whole program and may only be the last top-level statement; inside "
        "a loop or a scoped avoid it would cut the block short. Use `go to` inside blocks.",
        "start at door\nloop 2 < go to pillar; stop at door >\n",
    ),
    "E106": CodeDoc(
        "loop count is not a whole number",
        "The count of `loop N` must be a whole number of repetitions, written without a "
        "decimal point.",
        "start at door\nloop 2.5 < go to pillar >\n",
    ),
    "E107": CodeDoc(
        "loop count below 1",
        "`loop N` repeats its body N times; N must be at least 1. Delete the block instead of "
        "writing `loop 0`.",
        "start at door\nloop 0 < go to pillar >\n",
    ),
    "E108": CodeDoc(
        "negative avoid distance",
        "The distance of `avoid L within R` is a radius in metres around the landmark and "
        "cannot be negative.",
        "start at door\navoid sign within -1 m\ngo to pillar\n",
    ),
    "W101": CodeDoc(
        "edit with no later move",
        "`avoid L`, `left at L` and `right at L` change the next move; when no move (`go to`, "
        "`stop at`, `visit`) can run after the edit, it has no effect. `wait` and `do` are not "
        "moves: an edit before them still applies to the move after them.",
        "start at door\ngo to pillar\nright at pillar\n",
    ),
    "W102": CodeDoc(
        "`loop 1`",
        "A loop with count 1 runs its body once, exactly as if the block were not there.",
        "start at door\nloop 1 < go to pillar >\n",
    ),
    "W103": CodeDoc(
        "empty block",
        "A `loop` or scoped `avoid` block contains no statements, so it does nothing.",
        "start at door\nloop 3 < >\n",
    ),
    "E201": CodeDoc(
        "unknown landmark",
        "The program names a landmark that the world's landmark file does not define. The help "
        "suggests up to three defined names that are close; a secondary label points at the "
        "landmark file. Check the spelling, or add the landmark to the file.",
        "start at door\ngo to pilar   (the landmark file defines `pillar`)\n",
    ),
    "E120": CodeDoc(
        "negative duration",
        "The duration of `wait D` or `budget D` is a number of seconds (`s`) or minutes "
        "(`min`) and cannot be negative.",
        "start at door\nwait -5 s\n",
    ),
    "E121": CodeDoc(
        "second `budget`",
        "A program has at most one time budget: it bounds the estimated duration of the whole "
        "program.",
        "budget 5 min\nstart at door\nbudget 10 min\n",
    ),
    "E122": CodeDoc(
        "`budget` inside a block",
        "A budget is about the whole program, so it stands at the top level (before `start at` "
        "or anywhere after it), never inside `loop` or `avoid` blocks.",
        "start at door\nloop 2 < budget 1 min; go to pillar >\n",
    ),
    "E123": CodeDoc(
        "landmark listed twice in `visit`",
        "`visit a, b, c` goes to every listed landmark once, in the best order; a name listed "
        "twice is almost certainly a mistake. A secondary label shows the first listing.",
        "start at door\nvisit pillar, sign, pillar\n",
    ),
    "E124": CodeDoc(
        "too many landmarks in `visit`",
        "The best order of a `visit` is found exactly (Held-Karp), whose work grows as 2^n; "
        "at most 12 landmarks are allowed. Split a longer list into several `visit` statements.",
        "start at door\nvisit a, b, c, d, e, f, g, h, i, j, k, l, m\n",
    ),
    "E210": CodeDoc(
        "unknown action",
        "`do ACTION` names an action that `world.toml` does not declare under `[actions.NAME]`. "
        "The help suggests up to three declared names that are close; a secondary label points "
        "at the world file. Names are compared after Unicode NFC normalisation.",
        "start at door\ndo foto   (world.toml declares `[actions.photo]`)\n",
    ),
}
