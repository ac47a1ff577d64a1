"""A cache entry's bytes: round trip, and anything that is not exactly a sound entry is None."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from navlang.cache_entry import MAGIC, pack, unpack

NAMES = ("points", "ids", "empty")


def arrays() -> dict[str, np.ndarray]:
    return {
        "points": np.arange(12, dtype=np.float32).reshape(4, 3),
        "ids": np.array([7, -2, 40], np.int64),
        "empty": np.zeros((0, 128), np.uint8),
    }


def test_round_trip_gives_equal_writable_arrays() -> None:
    meta, found = unpack(pack("f/1", "k", '{"a": 1}', arrays()), "f/1", "k", NAMES) or ("", {})
    assert meta == '{"a": 1}'
    for name, array in arrays().items():
        assert found[name].dtype == array.dtype and np.array_equal(found[name], array)
        found[name][...] = 0  # a roadmap's search matrix is edited in place
    assert pack("f/1", "k", "", arrays()) == pack("f/1", "k", "", arrays())


@pytest.mark.parametrize(
    ("fmt", "key", "names"),
    [("f/2", "k", NAMES), ("f/1", "other", NAMES), ("f/1", "k", ("points", "ids"))],
)
def test_another_format_key_or_set_of_arrays_is_a_miss(
    fmt: str, key: str, names: tuple[str, ...]
) -> None:
    assert unpack(pack("f/1", "k", "", arrays()), fmt, key, names) is None


def split(data: bytes) -> tuple[dict[str, Any], bytes]:
    """An entry's header and the bytes after it."""
    start = len(MAGIC) + 8
    end = start + int.from_bytes(data[len(MAGIC) : start], "little")
    return json.loads(data[start:end]), data[end:]


def joined(header: dict[str, Any], data: bytes) -> bytes:
    text = json.dumps(header).encode()
    return MAGIC + len(text).to_bytes(8, "little") + text + data


def rewritten(change: str) -> bytes:
    """A sound entry with its header's layout or its data altered as `change` says."""
    header, data = split(pack("f/1", "k", "", arrays()))
    if change == "object dtype":
        header["layout"][1][1] = "|O"
    elif change == "gap":
        header["layout"][1][3] += 8
    elif change == "too long":
        header["layout"][0][2] = [400, 3]
    elif change == "negative":
        header["layout"][0][2] = [-4, 3]
    elif change == "one byte more":
        data += b"\0"
    elif change == "flipped byte":
        data = data[:3] + bytes([data[3] ^ 1]) + data[4:]
    elif change == "other meta":
        header["meta"] = "x"
    elif change == "extra key":
        header["extra"] = 1
    return joined(header, data)


@pytest.mark.parametrize(
    "change",
    [
        "object dtype",
        "gap",
        "too long",
        "negative",
        "one byte more",
        "flipped byte",
        "other meta",
        "extra key",
    ],
)
def test_a_layout_that_lies_or_altered_data_is_a_miss(change: str) -> None:
    assert unpack(rewritten("none"), "f/1", "k", NAMES) is not None
    assert unpack(rewritten(change), "f/1", "k", NAMES) is None


def test_truncated_bytes_are_a_miss() -> None:
    data = pack("f/1", "k", "", arrays())
    for end in (0, 10, len(data) // 2, len(data) - 1):
        assert unpack(data[:end], "f/1", "k", NAMES) is None


def test_another_magic_or_a_header_length_that_lies_is_a_miss() -> None:
    data = pack("f/1", "k", "", arrays())
    header, rest = split(data)
    text = json.dumps(header).encode()
    assert unpack(b"x" + data[1:], "f/1", "k", NAMES) is None
    for length in (0, len(text) - 1, len(text) + 1, 2**62):
        lying = MAGIC + length.to_bytes(8, "little") + text + rest
        assert unpack(lying, "f/1", "k", NAMES) is None
