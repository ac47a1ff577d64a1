"""Text that YAML readers of every version read back as written: numbers that YAML 1.1
(PyYAML, which most ROS Python scripts use) and YAML 1.2 (ruamel.yaml) both take for floats,
and comments that no name can break out of."""

from __future__ import annotations

import unicodedata


def yaml_float(value: float) -> str:
    """The shortest round-trip decimal, with a `.` in the mantissa: YAML 1.1 reads `3e-06` and
    `1e+16` as strings (its float pattern needs the dot), `3.0e-06` and `1.0e+16` as floats."""
    text = repr(float(value) + 0.0)
    mantissa, e, exponent = text.partition("e")
    if e and "." not in mantissa:
        return f"{mantissa}.0e{exponent}"
    return text


def comment_text(text: str) -> str:
    """`text` safe inside a `#` comment: every character YAML (1.1 or 1.2) could take for a
    line break (LF, CR, NEL, U+2028, U+2029) and every other control or format character is
    written as a `\\uXXXX` escape, so a program named `a\\nb.nav` cannot end the comment."""
    return "".join(
        f"\\u{ord(c):04x}" if unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp") else c
        for c in text
    )
