"""Image sizes from file headers (PNM, PNG, BMP, JPEG), read before any decoding so an image
that declares absurd dimensions is refused without allocating its pixels."""

from __future__ import annotations

import struct

PNM_MAGIC = (b"P1", b"P2", b"P3", b"P4", b"P5", b"P6")


def declared_size(head: bytes) -> tuple[int, int] | None:
    """(width, height) the header declares, or None when the format is not one we parse
    or the header is cut short."""
    if head[:2] in PNM_MAGIC:
        return _pnm(head)
    if head.startswith(b"\x89PNG\r\n\x1a\n") and len(head) >= 24:
        width, height = struct.unpack(">II", head[16:24])
        return int(width), int(height)
    if head.startswith(b"BM") and len(head) >= 26:
        width, height = struct.unpack("<ii", head[18:26])
        return abs(int(width)), abs(int(height))
    if head.startswith(b"\xff\xd8"):
        return _jpeg(head)
    return None


def _pnm(head: bytes) -> tuple[int, int] | None:
    numbers: list[int] = []
    index = 2
    while len(numbers) < 2 and index < len(head):
        char = head[index : index + 1]
        if char == b"#":
            end = head.find(b"\n", index)
            if end < 0:
                return None
            index = end + 1
        elif char.isspace():
            index += 1
        elif char.isdigit():
            start = index
            while index < len(head) and head[index : index + 1].isdigit():
                index += 1
            numbers.append(int(head[start:index]))
        else:
            return None
    return (numbers[0], numbers[1]) if len(numbers) == 2 else None


def _jpeg(head: bytes) -> tuple[int, int] | None:
    index = 2
    while index + 9 < len(head):
        if head[index] != 0xFF:
            return None
        marker = head[index + 1]
        length = struct.unpack(">H", head[index + 2 : index + 4])[0]
        # start-of-frame markers carry the size; C4/C8/CC are other tables
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            height, width = struct.unpack(">HH", head[index + 5 : index + 9])
            return int(width), int(height)
        index += 2 + length
    return None
