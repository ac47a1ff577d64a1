"""`client`: a pytest-lsp client connected to a fresh `navlang lsp` for each test."""

from __future__ import annotations

import pytest_lsp
from lsp_client import CONFIG, initialise
from pytest_lsp import LanguageClient


@pytest_lsp.fixture(config=CONFIG)
async def client(lsp_client: LanguageClient):  # type: ignore[no-untyped-def]
    await initialise(lsp_client)
    yield
    await lsp_client.shutdown_session()
