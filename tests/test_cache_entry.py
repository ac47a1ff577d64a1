"""A cache entry's bytes: round trip, and anything that is not exactly a sound entry is None."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

from navlang.cache_entry import pack, unpack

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


def rewritten(change: str) -> bytes:
    """A sound entry with its header's layout or its data altered as `change` says."""
    with np.load(io.BytesIO(pack("f/1", "k", "", arrays()))) as archive:
        header = json.loads(str(archive["header"]))
        meta, data = archive["meta"], archive["data"]
    if change == "object dtype":
        header["layout"][1][1] = "|O"
    elif change == "gap":
        header["layout"][1][3] += 8
    elif change == "too long":
        header["layout"][0][2] = [400, 3]
    elif change == "negative":
        header["layout"][0][2] = [-4, 3]
    elif change == "one byte more":
        data = np.concatenate([data, np.zeros(1, np.uint8)])
    elif change == "flipped byte":
        data = data.copy()
        data[3] ^= 1
    buffer = io.BytesIO()
    np.savez(buffer, header=np.array(json.dumps(header)), meta=meta, data=data)
    return buffer.getvalue()


@pytest.mark.parametrize(
    "change", ["object dtype", "gap", "too long", "negative", "one byte more", "flipped byte"]
)
def test_a_layout_that_lies_or_altered_data_is_a_miss(change: str) -> None:
    assert unpack(rewritten("none"), "f/1", "k", NAMES) is not None
    assert unpack(rewritten(change), "f/1", "k", NAMES) is None


def test_truncated_bytes_are_a_miss() -> None:
    data = pack("f/1", "k", "", arrays())
    for end in (0, 10, len(data) // 2, len(data) - 1):
        assert unpack(data[:end], "f/1", "k", NAMES) is None
