"""JUnit XML for CI systems that show test reports: one test case per program.

A failure carries the diff (or the diagnostic) as its text. There are no times or host names, so
the same results give the same bytes.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass


@dataclass(frozen=True)
class Case:
    """`outcome` is "passed", "failed", "error" or "skipped"; `text` goes in the element."""

    name: str
    classname: str
    outcome: str
    message: str = ""
    text: str = ""


def junit_xml(cases: list[Case], suite: str = "navlang test") -> str:
    counts = {k: sum(c.outcome == k for c in cases) for k in ("failed", "error", "skipped")}
    root = ET.Element("testsuites")
    element = ET.SubElement(
        root,
        "testsuite",
        name=suite,
        tests=str(len(cases)),
        failures=str(counts["failed"]),
        errors=str(counts["error"]),
        skipped=str(counts["skipped"]),
    )
    for case in cases:
        item = ET.SubElement(element, "testcase", classname=case.classname, name=case.name)
        if case.outcome == "passed":
            continue
        tag = {"failed": "failure", "error": "error", "skipped": "skipped"}[case.outcome]
        detail = ET.SubElement(item, tag, message=case.message)
        detail.text = _printable(case.text) or None
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, "unicode") + "\n"


def _printable(text: str) -> str:
    # XML 1.0 cannot carry most control characters, which a diff of a binary file may hold.
    return "".join(
        c if c in "\t\n\r" or (c >= " " and c not in "\ufffe\uffff") else f"\\x{ord(c):02x}"
        for c in text
    )
