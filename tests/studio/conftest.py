"""Each test module of the studio gets its own copy of the office sample and, when it asks for
`client`, its own server over that copy (started on mcs1.nav)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.studio.studio_fixtures import Client, office_copy, serving


@pytest.fixture(scope="module")
def world(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return office_copy(tmp_path_factory.mktemp("studio"))


@pytest.fixture(scope="module")
def client(world: Path) -> Iterator[Client]:
    with serving(world, "mcs1.nav") as c:
        yield c
