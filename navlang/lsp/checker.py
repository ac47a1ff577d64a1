"""Diagnostics as the user types: each change asks for a check of its document; one check per
document runs at a time, in a worker thread, and a check overtaken by a newer version is
dropped (the engine stops its compile at the next command) so only current diagnostics are
published."""

from __future__ import annotations

import asyncio
from pathlib import Path

from lsprotocol import types

from navlang.lsp.context import Context
from navlang.lsp.diagnostics import to_lsp
from navlang.workspace.engine import Analysis


class Checker:
    def __init__(self, context: Context) -> None:
        self.context = context
        self._wanted: set[Path] = set()
        self._running: dict[Path, asyncio.Task[None]] = {}

    def request(self, path: Path) -> None:
        """Check `path` again (called on the event loop thread)."""
        self._wanted.add(path)
        if path not in self._running:
            self._running[path] = asyncio.get_running_loop().create_task(self._run(path))

    async def _run(self, path: Path) -> None:
        engine = self.context.engine
        try:
            while path in self._wanted:
                self._wanted.discard(path)
                analysis = await asyncio.to_thread(engine.analyse, path)
                if analysis is None or analysis.superseded:
                    continue
                if path in self._wanted or not engine.is_current(path, analysis.version):
                    continue
                self.publish(analysis)
        except Exception as exc:  # a bug in one check must not stop the others
            self.context.log_error(f"checking {path}", exc)
        finally:
            self._running.pop(path, None)

    def publish(self, analysis: Analysis) -> None:
        context = self.context
        # Positions are the client's, in the text the analysis read (it is current: a newer
        # version would be waiting to be checked).
        source = context.source(context.uri(analysis.path))
        texts = context.texts()
        found = (
            [to_lsp(d, source, texts, context.encoding, context.uri) for d in analysis.diagnostics]
            if source
            else []
        )
        context.server.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(
                uri=context.uri(analysis.path), diagnostics=found, version=analysis.version
            )
        )

    def clear(self, path: Path) -> None:
        self._wanted.discard(path)
        self.context.server.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=self.context.uri(path), diagnostics=[])
        )
