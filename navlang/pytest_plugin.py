"""The pytest plugin: every `X.nav` as one test item against its expected file, the same test
`navlang test` runs (`navlang.goldens`), on pytest's engines (xdist, --junitxml, CI matrices).

Off unless `--navlang` is given or the ini option `navlang = true` is set, and importing this
module costs nothing more than pytest's own: navlang's compiler is imported when the first item
runs. Items of one world share its loaded world and roadmap within a process, and carry an
`xdist_group` mark per world, so `pytest -n auto --dist loadgroup` loads each world once per
worker. A face of its own: it imports no other face.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from navlang.goldens.case import Result
    from navlang.goldens.outputs import GoldenCompiler

CACHE_ENV = "NAVLANG_CACHE_DIR"
_COMPILER = pytest.StashKey["GoldenCompiler"]()
# Warnings already raised in this process, by (file, line, text).
_WARNED = pytest.StashKey[set[tuple[str, int, str]]]()
_CACHE_PROBLEM = pytest.StashKey[str]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("navlang", "navlang golden tests")
    group.addoption(
        "--navlang",
        action="store_true",
        default=False,
        help="collect every X.nav as a test against X.path.json or X.stderr beside it",
    )
    group.addoption(
        "--navlang-bless",
        action="store_true",
        default=False,
        help="write the expected files of navlang items from the current output",
    )
    group.addoption(
        "--navlang-shard",
        metavar="K/N",
        default=None,
        help="run only the K-th of N equal shares of the navlang items (a CI matrix of N jobs)",
    )
    group.addoption(
        "--navlang-cache-dir",
        metavar="DIR",
        default=None,
        help=f"roadmap cache folder shared by workers and jobs (default: ${CACHE_ENV}, else none)",
    )
    group.addoption(
        "--navlang-cache-max-mb",
        metavar="MB",
        type=int,
        default=None,
        help="largest size of the roadmap cache folder (default: navlang's, 1024)",
    )
    parser.addini("navlang", type="bool", default=False, help="collect navlang golden tests")


def _enabled(config: pytest.Config) -> bool:
    return bool(config.getoption("navlang") or config.getini("navlang"))


def pytest_configure(config: pytest.Config) -> None:
    if not _enabled(config):
        return
    config.addinivalue_line("markers", "xdist_group(name): the items' world (pytest-xdist)")
    shard = config.getoption("navlang_shard")
    if shard is not None:
        from navlang.goldens.shard import ShardError, parse_shard

        try:
            parse_shard(shard)
        except ShardError as exc:
            raise pytest.UsageError(f"--navlang-shard: {exc}") from None
    max_mb = config.getoption("navlang_cache_max_mb")
    if max_mb is not None and max_mb < 1:  # as `navlang test --cache-max-mb` refuses it
        raise pytest.UsageError(f"--navlang-cache-max-mb: must be at least 1: {max_mb}")
    folder = _cache_folder(config)
    if folder is not None and not hasattr(config, "workerinput"):  # once, not per xdist worker
        from navlang.cachedir import refusal

        problem = refusal(folder)
        if problem is not None:
            config.stash[_CACHE_PROBLEM] = f"navlang: warning: {problem}"


def pytest_terminal_summary(terminalreporter: Any, config: pytest.Config) -> None:
    # The same line as `navlang test` prints; with -q too, where pytest's header is not shown.
    problem = config.stash.get(_CACHE_PROBLEM, None)
    if problem is not None:
        terminalreporter.write_line(problem, yellow=True)


def _cache_folder(config: pytest.Config) -> Path | None:
    folder = config.getoption("navlang_cache_dir") or os.environ.get(CACHE_ENV)
    return Path(folder) if folder else None


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Collector | None:
    if file_path.suffix != ".nav" or not _enabled(parent.config):
        return None
    return NavFile.from_parent(parent, path=file_path)


def pytest_collection_modifyitems(
    session: pytest.Session, config: pytest.Config, items: list[pytest.Item]
) -> None:
    shard = config.getoption("navlang_shard")
    if not _enabled(config) or shard is None:
        return
    from navlang.goldens.shard import parse_shard
    from navlang.goldens.shard import shard as share

    ours = [item for item in items if isinstance(item, NavItem)]
    k, n = parse_shard(shard)
    keys = [(item.world_key, _relative(item.path, config.rootpath)) for item in ours]
    kept = {id(item) for item in share(ours, keys, k, n)}
    deselected = [item for item in ours if id(item) not in kept]
    if deselected:
        config.hook.pytest_deselected(items=deselected)
        items[:] = [item for item in items if not (isinstance(item, NavItem)) or id(item) in kept]


def _compiler(config: pytest.Config) -> GoldenCompiler:
    """One compiler per process (per xdist worker): it keeps each world loaded."""
    if _COMPILER not in config.stash:
        from navlang.cachedir import DEFAULT_MAX_MB, CacheFolder, unusable
        from navlang.goldens.outputs import GoldenCompiler

        folder = _cache_folder(config)
        max_mb = config.getoption("navlang_cache_max_mb") or DEFAULT_MAX_MB
        usable = folder is not None and unusable(folder) is None
        cache = CacheFolder(folder, max_mb * 1024 * 1024) if usable and folder else None
        config.stash[_COMPILER] = GoldenCompiler(cache=cache)
    return config.stash[_COMPILER]


def _relative(path: Path, root: Path) -> str:
    try:
        return path.relative_to(root).as_posix()
    except ValueError:
        return path.as_posix()


class NavFile(pytest.File):
    def collect(self) -> list[pytest.Item]:
        from navlang.world.discover import find_world

        world = find_world(self.path)
        key = _relative(world.resolve(), self.config.rootpath) if world else ""
        group = key or "no world"
        extra: dict[str, str] = {}
        if getattr(self.config.option, "loadgroup", False):
            # An xdist worker under `--dist loadgroup`: its scheduler groups items by the
            # `@group` end of their node ids. pytest-xdist 3.8.0 appends it by assigning an
            # attribute pytest 9.2 no longer reads its node ids from, so the id is given here.
            extra["nodeid"] = f"{self.nodeid}::{self.path.name}@{group}"
        item = NavItem.from_parent(self, name=self.path.name, world_key=key, **extra)
        # One group per world: `--dist loadgroup` sends a world's items to one worker.
        item.add_marker(pytest.mark.xdist_group(name=group))
        return [item]


class NavFailure(Exception):
    """A navlang item failed; the text is what pytest shows."""


class NavlangWarning(UserWarning):
    """A warning of a program whose golden test ran (`W521`: the path crosses an obstacle, …)."""


class NavItem(pytest.Item):
    def __init__(self, *, world_key: str, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.world_key = world_key
        # Plugins written for function items (pytest-lsp 1.0.1's runtest wrapper) fail on an
        # item without fixtures' values; an item with none runs under them unchanged.
        self.funcargs: dict[str, Any] = {}

    def runtest(self) -> None:
        from navlang.goldens.case import run_case
        from navlang.goldens.expected import Status

        bless = bool(self.config.getoption("navlang_bless"))
        # Relative to the current folder, so diffs and messages name the files as
        # `navlang test` run here would.
        program = Path(os.path.relpath(self.path))
        result = run_case(_compiler(self.config), program, bless_it=bless)
        if result.warnings:
            self._warn(result)
        status = result.verdict.status
        if result.blessed or status is Status.PASSED:
            return
        if status is Status.MISSING and not self._named():
            # Reported at the program, not at this line of the plugin (`pytest -rs`).
            raise pytest.skip.Exception(
                f"no expected file (write one with --navlang-bless): {self._shown()}",
                _use_item_location=True,
            )
        raise NavFailure(self._failure(result))

    def _warn(self, result: Result) -> None:
        """Raise the program's warnings as pytest warnings where they point (the program's
        line, or a world file's), since a path file holds none; `-W error` fails on them. A
        world file's warning comes with every program of that world: it is raised at the first
        of them that runs in this process, not once per program."""
        import warnings

        from navlang.report import render

        warned = self.config.stash.setdefault(_WARNED, set())
        for found in result.warnings:
            at = found.primary.span if found.primary else None
            file, line = (at.file, at.line) if at else (found.file or str(self.path), 1)
            text = render([found], "text").rstrip()
            if (file, line, text) not in warned:
                warned.add((file, line, text))
                warnings.warn_explicit(NavlangWarning(text), NavlangWarning, file, line)

    def _named(self) -> bool:
        """Named on pytest's command line (not found in a folder)."""
        given = {Path(arg.split("::")[0]).resolve() for arg in self.config.args}
        return self.path.resolve() in given

    def _shown(self) -> str:
        return _relative(self.path, self.config.rootpath)

    def _failure(self, result: Result) -> str:
        from navlang.goldens.expected import Status
        from navlang.report import render

        verdict = result.verdict
        bless = f"pytest --navlang --navlang-bless {self._shown()}"
        if verdict.status is Status.MISSING:
            return (
                f"{self._shown()} has no expected file (.path.json or .stderr) to test it "
                f"against; write one from the current output with `{bless}`"
            )
        if verdict.problem is not None:
            return render([verdict.problem], "text")
        return f"{verdict.diff}if the new output is right, accept it with `{bless}`"

    def repr_failure(
        self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None
    ) -> str | Any:
        if isinstance(excinfo.value, NavFailure):
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, f"navlang: {self._shown()}"
