"""The positioned JSON decoder behind pose-graph errors: every key, value and item is found."""

from __future__ import annotations

import json
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from navlang.world.posejson import _Array, _Object, _positioned_loads, _token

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
        assert set(value.keys_at) == set(value) == set(value.values_at)
        for key, item in value.items():
            assert json.loads(_token(text, value.keys_at[key])) == key
            _check_at(item, text, value.values_at[key])
    elif isinstance(value, _Array):
        assert len(value.items_at) == len(value)
        for at, item in zip(value.items_at, value, strict=True):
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
