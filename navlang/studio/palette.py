"""The command palette (the paper's motion-command panel): one entry per statement of the
language, taken from the motion graph's command kinds, so a new statement shows up here when
the front end adds it. `{landmark}` in a template is replaced by the landmark picked."""

from __future__ import annotations

from navlang.lang.motion import Kind

# What follows the keyword, for kinds whose argument is not one landmark name.
# Keyed by the keyword, so a kind the front end does not have yet is simply not listed.
ARGUMENTS = {
    "loop": " 2 <\n    \n>",
    "wait": " 5 s",
    "budget": " 10 min",
    "do": " ACTION",
    "visit": " {landmark}",
}
BLOCKS = (("avoid … within … <>", "avoid {landmark} within 1 m <\n    \n>"),)


def statements() -> list[dict[str, object]]:
    """{title, template, landmark} for each statement, in the order the kinds are declared."""
    out: list[dict[str, object]] = []
    for kind in Kind:
        if "_" in kind.value:
            continue  # avoid_begin/avoid_end are the lowering's own nodes, not statements
        takes_landmark = kind.is_search or kind.is_edit
        argument = " {landmark}" if takes_landmark else ARGUMENTS.get(kind.value, "")
        template = kind.value + argument
        out.append(
            {"title": kind.value, "template": template, "landmark": "{landmark}" in template}
        )
    for title, template in BLOCKS:
        out.append({"title": title, "template": template, "landmark": True})
    return out
