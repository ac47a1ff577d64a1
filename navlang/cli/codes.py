"""Diagnostic codes of the command line itself (E90x): the run could not be carried out.

Unlike every other error code, these exit with 2 (DECISIONS: exit codes). They reach the
chosen diagnostic format too, so a CI step reading a JSON or SARIF document from stdout gets
one when the command line, not a program, is at fault.
"""

from __future__ import annotations

from navlang.diagnostics import CodeDoc

CODES: dict[str, CodeDoc] = {
    "E900": CodeDoc(
        "the command line cannot be carried out",
        "A path given on the command line does not exist or is the wrong kind of file, two "
        "options contradict each other, or an option's value is out of range. Nothing was "
        "compiled or written. The message says which argument; `navlang COMMAND --help` lists "
        "the options. The exit code is 2, as for every usage error. Options that argparse itself "
        "cannot read (an unknown option, a missing value) print its usage text instead.",
        "navlang check --error-format json nosuch.nav",
    ),
    "E901": CodeDoc(
        "an output file cannot be written",
        "navlang could not write an output file: no permission, a full disk, or a folder in the "
        "way. Nothing is left half-written: the file at that name, if any, is as it was. The "
        "exit code is 2.",
        "navlang compile mcs1.nav -o /proc/mcs1.path.json --error-format json",
    ),
}
