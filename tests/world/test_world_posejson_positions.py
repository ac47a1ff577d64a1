"""The positioned JSON decoder behind pose-graph errors: every key, value and item is found."""

from __future__ import annotations

import json
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from navlang.world.posejson import _Array, _members, _Object, _positioned_loads, _token

SCALARS = (
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text()
)
VALUES = st.recursive(
    SCALARS, lambda inner: st.lists(inner) | st.dictionaries(st.text(), inner), max_leaves=30
)


def _check(value: Any, text: str) -> None:
    if isinstance(value, _Object):
        members = _members(text, value.offset)
        assert [json.loads(_token(text, key)) for key, _ in members] == list(value)
        for (_, at), item in zip(members, value.values(), strict=True):
            _check_at(item, text, at)
    elif isinstance(value, _Array):
        members = _members(text, value.offset)
        assert len(members) == len(value)
        for (at, _), item in zip(members, value, strict=True):
            _check_at(item, text, at)


def _check_at(item: Any, text: str, at: int) -> None:
    if isinstance(item, dict | list):
        assert item.offset == at  # type: ignore[union-attr]
        _check(item, text)
    else:
        assert json.loads(_token(text, at)) == item


@settings(max_examples=300, deadline=None)
@given(VALUES, st.sampled_from([None, 0, 2]), st.booleans())
def test_every_member_is_located(value: Any, indent: int | None, ascii_only: bool) -> None:
    text = json.dumps(value, indent=indent, ensure_ascii=ascii_only)
    decoded = _positioned_loads(text)
    assert decoded == value
    _check(decoded, text)
