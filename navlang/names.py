"""How names are compared: after Unicode NFC normalisation (DECISIONS: Round 2, Names).

`café` typed with a combining accent and with the precomposed letter look the same and must
name the same landmark (or action, or world key). Stdlib only, so the language front end and
the world can both import it. Lookups use the normal form as the key; output files keep the
spelling of the file that defines the name.
"""

from __future__ import annotations

import unicodedata


def normal_name(name: str) -> str:
    """The form two names are compared in."""
    # Most names are ASCII, which NFC leaves alone; skip the table look-ups for them.
    return name if name.isascii() else unicodedata.normalize("NFC", name)
