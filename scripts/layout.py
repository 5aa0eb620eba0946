"""Writes the file list of docs/architecture.md: every source file of the Rust
crates and of the Python package, with the first line of its module doc, in
the section between the ``<!-- files -->`` markers:
``python scripts/layout.py --write``. tests/test_architecture.py checks that
the section is current, so the layout the docs describe is the layout there is.
"""

from __future__ import annotations

import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "architecture.md"
COMMAND = "python scripts/layout.py --write"
START, END = "<!-- files -->", "<!-- /files -->"
#: the source trees listed, in order
TREES = (
    "crates/hyperarm/src",
    "crates/hyperarm-py/src",
    "crates/hyperarm-c/src",
    "python/hyperarm",
)
_DOCSTRING = re.compile(r'\A(?:\s*#[^\n]*\n)*\s*[rRuU]?"""\s*(.*?)\s*(?:\n|""")', re.S)


def summary(path: pathlib.Path) -> str:
    """The first line of the module doc of ``path`` (``//!`` or a docstring)."""
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".rs":
        if 'include_str!("../README.md")' in text:
            return "the crate root: modules and re-exports (its docs: the crate's README.md)"
        for line in text.splitlines():
            if line.startswith("//!"):
                return line[3:].strip()
        return ""
    m = _DOCSTRING.match(text)
    return m.group(1).strip() if m else ""


def files() -> list[pathlib.Path]:
    """The source files the list covers."""
    out = []
    for tree in TREES:
        root = ROOT / tree
        if root.is_dir():
            out += sorted(
                p
                for p in root.rglob("*")
                if p.suffix in (".rs", ".py") and "__pycache__" not in p.parts
            )
    return out


def section() -> str:
    """The generated file list, markers included."""
    rows = [START, "```"]
    for p in files():
        rel = p.relative_to(ROOT).as_posix()
        doc = summary(p)
        rows.append(f"{rel:<50} {doc}".rstrip())
    rows += ["```", END]
    return "\n".join(rows)


def updated(text: str) -> str:
    """``text`` (docs/architecture.md) with its file list regenerated."""
    i, j = text.index(START), text.index(END) + len(END)
    return text[:i] + section() + text[j:]


if __name__ == "__main__":
    current = DOC.read_text(encoding="utf-8")
    if "--write" in sys.argv[1:]:
        DOC.write_text(updated(current), encoding="utf-8")
    else:
        sys.stdout.write(section() + "\n")
