"""Netpbm grey and colour images (PGM `P2`/`P5`, PPM `P3`/`P6`) with the file's own white.

A PNM header gives `maxval`, the value that is white (1 to 65535). ROS map_server (SDL_image)
and Nav2's map_io (GraphicsMagick) scale by it, so the shade of a pixel is value / maxval: in a
map written with maxval 100, 100 is free space. OpenCV returns the stored values of a binary
file unscaled and rescales a plain (ASCII) one with rounding down, so the map reader takes the
values and maxval from here and divides exactly. Other files, and PNM files this reader does
not accept (cut short, a bad header), are left to OpenCV.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

# magic -> (colour channels, binary raster)
_KINDS = {b"P2": (1, False), b"P3": (3, False), b"P5": (1, True), b"P6": (3, True)}
_MAX_VALUE = 65535
_SPACE = b" \t\n\r\v\f"
# byte -> is a digit; is a digit or whitespace
_DIGIT = np.zeros(256, dtype=bool)
_DIGIT[list(b"0123456789")] = True
_PLAIN = _DIGIT.copy()
_PLAIN[list(_SPACE)] = True


def decode_pnm(data: bytes) -> tuple[NDArray[np.uint16], int] | None:
    """(pixels, maxval) of a P2/P3/P5/P6 image: rows top-down, (height, width) or (height,
    width, 3), values clipped to maxval. None when `data` is no such image or is malformed."""
    kind = _KINDS.get(data[:2])
    if kind is None:
        return None
    channels, binary = kind
    header = _header(data)
    if header is None:
        return None
    (width, height, maxval), start = header
    if width < 1 or height < 1 or not 1 <= maxval <= _MAX_VALUE:
        return None
    count = width * height * channels
    values: NDArray[Any] | None
    if binary:
        dtype = np.dtype(np.uint8) if maxval < 256 else np.dtype(">u2")
        if len(data) - start < count * dtype.itemsize:
            return None
        values = np.frombuffer(data, dtype=dtype, count=count, offset=start)
    else:
        values = _plain_values(data, start)
        if values is None or values.shape[0] < count:
            return None
    pixels = np.minimum(values[:count], maxval).astype(np.uint16)
    shape = (height, width) if channels == 1 else (height, width, channels)
    return pixels.reshape(shape), maxval


def _plain_values(data: bytes, start: int) -> NDArray[np.int64] | None:
    """The whole numbers of a plain raster: digits and whitespace only (None otherwise), parsed
    in one vectorised call (8 bytes a value; a list of Python words would take 50)."""
    body = np.frombuffer(data, dtype=np.uint8, offset=start)
    if not _PLAIN[body].all() or not _DIGIT[body].any():
        return None  # (numpy reads text without a number as one 0)
    values: NDArray[np.int64] = np.fromstring(data[start:], dtype=np.int64, sep=" ")
    return values


def _header(data: bytes) -> tuple[tuple[int, int, int], int] | None:
    """Width, height and maxval, and the offset of the raster: after the single whitespace
    byte that ends the header. `#` comments run to the end of their line."""
    numbers: list[int] = []
    at = 2
    if data[at : at + 1] not in (b"#", *(bytes([c]) for c in _SPACE)):
        return None  # `P5` must be followed by whitespace (or a comment)
    while len(numbers) < 3:
        if at >= len(data):
            return None
        char = data[at]
        if char == ord("#"):
            ends = [i for i in (data.find(b"\n", at), data.find(b"\r", at)) if i >= 0]
            if not ends:
                return None
            at = min(ends) + 1
        elif char in _SPACE:
            at += 1
        elif 48 <= char <= 57:
            first = at
            while at < len(data) and 48 <= data[at] <= 57:
                at += 1
            if at - first > 6:
                return None  # no dimension or maxval of a map has this many digits
            numbers.append(int(data[first:at]))
        else:
            return None
    if at >= len(data) or data[at] not in _SPACE:
        return None
    return (numbers[0], numbers[1], numbers[2]), at + 1
