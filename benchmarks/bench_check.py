"""How fast is the front end? Prints a table with ratios and PASS/FAIL against the targets:

- `navlang check` on a 100-line program, as a whole cold process, at most 1.5x the time of
  `python -c "import lark"` measured in the same run (DECISIONS: speed targets);
- parsing a 10,000-line program in at most 1 s.

Process timings are the median of interleaved runs, after one warm-up run that fills the
bytecode cache and the landmark-name cache (a user's second `navlang check` onwards; both go to
temporary folders, and PYTHONDONTWRITEBYTECODE in the environment would otherwise make every run
compile navlang from source). Usage: python benchmarks/bench_check.py [--runs N].
Exits 1 when a target is missed.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from timing import cold_env

CHECK = "import sys; from navlang.cli import main; sys.exit(main(sys.argv[1:]))"
# The same command line with only the `check` subcommand registered: shows what building every
# subcommand's parser (and importing its module) adds to each start-up.
CHECK_ALONE = (
    "import argparse, sys; from navlang.cli import check; "
    "p = argparse.ArgumentParser(prog='navlang'); "
    "check.register(p.add_subparsers(dest='command', required=True)); "
    "a = p.parse_args(sys.argv[1:]); sys.exit(a.run(a))"
)
ROOT = Path(__file__).resolve().parent.parent


def program(lines: int) -> str:
    """A realistic program: one statement per line, a loop or scoped avoid every tenth line."""
    out = ["# generated for the benchmark", "start at door"]
    for i in range(lines - 3):
        if i % 10 == 9:
            out.append(f"loop 2 < go to corner_{i}; avoid sign within 1.5 m; go to pillar >")
        elif i % 10 == 4:
            out.append(f'avoid "sign {i}" within 2 m < go to exit_{i}; right at exit_{i} >')
        else:
            out.append(["go to pillar", f"go to room_{i}", "avoid sign", "left at pillar"][i % 4])
    out.append("stop at door")
    return "\n".join(out) + "\n"


def time_process(argv: list[str], env: dict[str, str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=False, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()
    sys.setrecursionlimit(1000)

    with tempfile.TemporaryDirectory() as tmp:
        # landmark names, warmed up
        env = cold_env(Path(tmp) / "pycache", NAVLANG_CACHE_DIR=str(Path(tmp) / "cache"))
        small = Path(tmp) / "p100.nav"
        small.write_text(program(100), encoding="utf-8")
        commands = {
            "python -c pass": [sys.executable, "-c", "pass"],
            'python -c "import lark"': [sys.executable, "-c", "import lark"],
            "navlang check (100 lines)": [sys.executable, "-c", CHECK, "check", str(small)],
            "  same, check command alone": [sys.executable, "-c", CHECK_ALONE, "check", str(small)],
        }
        office = sorted((ROOT / "programs" / "office").glob("*.nav"))
        if office:  # with world discovery and the landmark file (ruamel.yaml)
            commands["  a shipped program, its world"] = [
                sys.executable,
                "-c",
                CHECK,
                "check",
                str(office[0]),
            ]
        for argv in commands.values():  # warm the file, bytecode and parser caches
            time_process(argv, env)
        samples: dict[str, list[float]] = {name: [] for name in commands}
        for _ in range(args.runs):
            for name, argv in commands.items():
                samples[name].append(time_process(argv, env))
        check = commands["navlang check (100 lines)"]
        code = subprocess.run(check, check=False, env=env).returncode
        assert code == 0, "the benchmark program does not check clean"

    from navlang.lang.parser import parse
    from navlang.lang.pipeline import front_end
    from navlang.source import SourceFile

    big = SourceFile("p10000.nav", program(10_000))
    parse(SourceFile("warm.nav", program(10)))
    start = time.perf_counter()
    parsed = parse(big)
    parse_time = time.perf_counter() - start
    assert parsed.program is not None
    start = time.perf_counter()
    front_end(big)
    front_time = time.perf_counter() - start

    median = {name: statistics.median(values) for name, values in samples.items()}
    lark_time = median['python -c "import lark"']
    check_ratio = median["navlang check (100 lines)"] / lark_time
    rows = [
        ("python -c pass", median["python -c pass"], "", ""),
        ('python -c "import lark"', lark_time, "1.00", ""),
        (
            "navlang check (100 lines)",
            median["navlang check (100 lines)"],
            f"{check_ratio:.2f}",
            "PASS" if check_ratio <= 1.5 else "FAIL (> 1.5x import lark)",
        ),
        *(
            (name, median[name], f"{median[name] / lark_time:.2f}", "(information)")
            for name in commands
            if name.startswith("  ")
        ),
        ("parse 10,000 lines", parse_time, "", "PASS" if parse_time <= 1.0 else "FAIL (> 1 s)"),
        ("front end 10,000 lines", front_time, "", "(information)"),
    ]
    print(f"{'measurement':32} {'seconds':>9} {'x lark':>7}  target")
    for name, seconds, ratio, verdict in rows:
        print(f"{name:32} {seconds:9.4f} {ratio:>7}  {verdict}")
    print(f"(median of {args.runs} cold processes each; python {sys.version.split()[0]})")
    return 0 if all(not row[3].startswith("FAIL") for row in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
