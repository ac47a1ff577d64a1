"""Shared command-line plumbing: common options, diagnostic output, exit codes."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from navlang.diagnostics import Diagnostic, Severity, Sink, error
from navlang.report import FORMATS, Sources, render, summary_line, use_colour, visible

if TYPE_CHECKING:
    from navlang.sarif import Tool

EXIT_OK = 0
EXIT_INPUT = 1
EXIT_USAGE = 2
EXIT_INTERNAL = 2


class UsageError(Exception):
    """A bad command line, a path on it that does not exist, or a failed write (exit 2)."""


def usage_diagnostic(exc: Exception) -> Diagnostic:
    """A usage error or failed write as a diagnostic, for the machine-readable formats."""
    return error("E900" if isinstance(exc, UsageError) else "E901", str(exc))


class DiagnosticFormat(argparse.Action):
    """`--error-format`, and `--format` where it is its alias: asking for two different
    formats is a usage error whichever comes first, since only one document can hold stdout."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: object,
        option_string: str | None = None,
    ) -> None:
        chosen = getattr(namespace, self.dest, None)
        if chosen is not None and chosen != values:
            raise argparse.ArgumentError(
                self,
                f"{values} conflicts with {chosen}, asked for already: give one diagnostic format",
            )
        setattr(namespace, self.dest, values)


def add_common(parser: argparse.ArgumentParser, *, diagnostic_format: bool = False) -> None:
    """Options every command takes. On commands whose output is diagnostics, `--format`
    is an alias of `--error-format` (DECISIONS: Command line)."""
    parser.add_argument(
        "--error-format",
        action=DiagnosticFormat,
        choices=FORMATS,
        default=None,
        help="how diagnostics are printed (default: text)",
    )
    if diagnostic_format:
        parser.add_argument(
            "--format",
            dest="error_format",
            action=DiagnosticFormat,
            choices=FORMATS,
            default=None,
            help="diagnostic format (same as --error-format)",
        )
    parser.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1: {text}")
    return value


def add_start_from(parser: argparse.ArgumentParser) -> None:
    """`--from`, for the commands that compile a program (`compile`, `explain`)."""
    parser.add_argument(
        "--from",
        dest="start_from",
        metavar="LANDMARK|node:ID",
        help="where the robot is: `start at` then searches from here",
    )


def add_budgets(parser: argparse.ArgumentParser, *, waypoints: bool = False) -> None:
    """`--max-steps`, and `--max-waypoints` on the commands that compile paths."""
    budgets = [("--max-steps", "most commands a program may execute")]
    if waypoints:
        budgets.append(("--max-waypoints", "most waypoints a compiled path may have"))
    for flag, what in budgets:
        parser.add_argument(
            flag, type=positive_int, default=100_000, metavar="N", help=f"{what} (default: 100000)"
        )


def error_format(args: argparse.Namespace) -> str:
    """`--error-format`, else the `--format` of a command whose output is diagnostics; a
    command's own `--format` (graph, landmark list) never picks the diagnostic format."""
    return getattr(args, "error_format", None) or "text"


def machine_diagnostics(args: argparse.Namespace) -> bool:
    """True when the diagnostics are a document (json, github, sarif): it then holds stdout
    alone (DECISIONS Round 2), so a CI step can redirect it to a file."""
    return error_format(args) != "text"


def human_stream(args: argparse.Namespace) -> TextIO:
    """Where the run's lines for people go (`wrote ...`, summaries, reports): stdout, or
    stderr when the diagnostics document holds stdout."""
    return sys.stderr if machine_diagnostics(args) else sys.stdout


def say(args: argparse.Namespace, line: str) -> None:
    """Print one line for people on `human_stream`."""
    stream = human_stream(args)
    stream.write(visible(line) + "\n")
    stream.flush()


def claim_stdout(args: argparse.Namespace, what: str, fix: str) -> None:
    """Called before a command writes `what` (its main output) to stdout: a usage error when
    the diagnostics document needs stdout, since a reader could not tell the two apart."""
    if machine_diagnostics(args):
        raise UsageError(
            f"--error-format {error_format(args)} writes the diagnostics to stdout, so {what} "
            f"cannot go there too; {fix}"
        )


def emit(
    args: argparse.Namespace,
    diagnostics: Iterable[Diagnostic],
    sources: Sources | None = None,
    *,
    summary: bool = True,
) -> int:
    """Print diagnostics in the chosen format, text on stderr and documents on stdout (then
    holding only that document); return the exit code they imply. Called once per run, so
    stdout holds one document."""
    sink = diagnostics if isinstance(diagnostics, Sink) else _sink(diagnostics)
    shown, omitted = sink.capped()
    fmt = error_format(args)
    stream = sys.stdout if fmt != "text" else sys.stderr
    if shown or fmt != "text":
        colour = fmt == "text" and use_colour(stream.isatty())
        tool = sarif_tool() if fmt == "sarif" else None
        text = render(shown, fmt, sources, colour=colour, omitted=omitted, tool=tool)
        if text:
            stream.write(text)
    if summary and fmt == "text":
        line = summary_line(sink.error_count(), sink.warning_count())
        if line:
            stream.write(f"{line}\n")
    stream.flush()
    return EXIT_INPUT if sink.has_errors else EXIT_OK


def sarif_tool() -> Tool:
    """navlang as SARIF names it: its version, the repository root of the current
    folder, and every registered code's docs (only the codes used are written)."""
    from navlang import __version__
    from navlang.codes import all_codes
    from navlang.sarif import Tool, repository_root

    rules = {code: doc for code, (_, doc) in all_codes().items()}
    return Tool(version=__version__, root=repository_root(Path.cwd()), rules=rules)


def _sink(diagnostics: Iterable[Diagnostic]) -> Sink:
    sink = Sink()
    sink.extend(diagnostics)
    return sink


def has_errors(diagnostics: Iterable[Diagnostic]) -> bool:
    return any(d.severity is Severity.ERROR for d in diagnostics)


# Files of a world, of its outputs or of a golden test. Named where a program goes they are a
# slip (tab completion offers `world.toml` beside `mcs1.nav`), and read as a program they would
# give a screen of syntax errors instead of saying so.
NOT_PROGRAMS = {
    ".toml": "a world file",
    ".yaml": "a YAML file (landmarks, map or rig)",
    ".yml": "a YAML file (landmarks, map or rig)",
    ".g2o": "a pose graph",
    ".json": "a JSON file (a path file, or a motion-command graph for `compile --graph`)",
    ".geojson": "a GeoJSON file",
    ".csv": "a CSV file",
    ".stderr": "an expected file of a golden test",
    ".pgm": "an image",
    ".png": "an image",
    ".jpg": "an image",
    ".jpeg": "an image",
}


def existing_program(text: str) -> Path:
    """`existing_path(text)`, refusing a file that is known not to be a program."""
    path = existing_path(text)
    what = NOT_PROGRAMS.get(path.suffix.lower())
    if what is not None and not path.is_dir():
        raise UsageError(
            f"{text} is {what}, not a program: programs are .nav files (give a folder to take "
            "every program in it)"
        )
    return path


def existing_path(text: str) -> Path:
    """`text` as a path that is there (what it is, a FIFO or a folder, its reader checks);
    a usage error saying why not, in the words of navlang.files."""
    from navlang.files import ReadError, read_regular

    path = Path(text)
    if not path.exists():
        try:
            read_regular(path, 0)
            reason = "does not exist"  # pragma: no cover - exists() said it is not there
        except ReadError as exc:
            reason = exc.reason
        raise UsageError(
            f"no such file or folder: {text}" if reason == "does not exist" else f"{text} {reason}"
        )
    return path


def output_file(text: str) -> Path:
    """A file `-o` names: its folder must exist. Only `--out-dir` creates folders, so a typo in
    `-o` does not scatter new folders about (even at the file-system root)."""
    from navlang.files import what_is

    path = Path(text)
    folder = path.parent
    found = what_is(folder)
    if found is None:
        raise UsageError(
            f"-o {text}: the folder {folder.as_posix()} does not exist; create it first"
        )
    if found != "a folder":
        raise UsageError(f"-o {text}: {folder.as_posix()} is {found}, not a folder")
    return path


def internal_error(debug: bool) -> int:
    if debug:
        import traceback

        traceback.print_exc()
    else:
        exc = sys.exc_info()[1]
        print(
            f"navlang: internal error: {type(exc).__name__}: {exc}\n"
            "this is a bug in navlang, not in your input: please report it to the navlang "
            "maintainers with the command you ran and its input files "
            "(run again with --debug to see the traceback)",
            file=sys.stderr,
        )
    return EXIT_INTERNAL
