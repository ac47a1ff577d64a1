"""Decoding image bytes with OpenCV, quietly.

OpenCV logs its own `[ERROR:...]` line to stderr for a corrupt file; navlang reports that
file as a diagnostic, and the extra line would break `--error-format json` on stderr.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def decode(data: bytes | np.ndarray, flags: int | None = None) -> Any:
    """The decoded image (numpy array), or None when the bytes are not an image."""
    import cv2

    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
    buffer = np.frombuffer(data, dtype=np.uint8) if isinstance(data, bytes) else data
    if buffer.size == 0:
        return None
    return cv2.imdecode(buffer, cv2.IMREAD_UNCHANGED if flags is None else flags)
