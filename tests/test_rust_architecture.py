"""The shape of the Rust crates, checked from their sources.

- the modules of each crate (``hyperarm``, ``hyperarm-py``) refer to one
  another without a cycle: a module depends on every module it names in a
  ``use`` or a ``crate::`` / ``super::`` path outside its tests, and a parent
  on the children it declares, so a child must not reach back into its
  parent's namespace (it names its siblings instead);
- no source file is over :data:`MAX_FILE_LINES` lines outside its unit tests,
  and no function over :data:`MAX_FUNCTION_LINES` unless its doc comment says
  why the kernel is clearer whole (the phrase :data:`WHOLE`).
"""

from __future__ import annotations

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
CRATES = {
    "hyperarm": ROOT / "crates" / "hyperarm" / "src",
    "hyperarm-py": ROOT / "crates" / "hyperarm-py" / "src",
    "hyperarm-c": ROOT / "crates" / "hyperarm-c" / "src",
}
MAX_FILE_LINES = 800
MAX_FUNCTION_LINES = 80
#: What the doc comment of a longer function says.
WHOLE = "clearer whole"

_COMMENT = re.compile(r"//.*?$", re.M)
_STRING = re.compile(r'"(?:\\.|[^"\\])*"')
_USE = re.compile(r"\buse\s+((?:crate|super|self)\b[^;]*);", re.S)
_PATH = re.compile(r"(?<![\w$])(crate|super)((?:::\w+)+)")
_MOD = re.compile(r"^[ \t]*(?:pub(?:\([\w:]+\))?\s+)?mod\s+(\w+)\s*;", re.M)
_FN = re.compile(r"^([ \t]*)(?:pub(?:\([\w:]+\))?\s+)?(?:const\s+)?(?:unsafe\s+)?fn\s+(\w+)", re.M)


def _sources(src: pathlib.Path) -> list[pathlib.Path]:
    return sorted(p for p in src.rglob("*.rs") if p.name != "tests.rs" and "tests" not in p.parts)


def _module(src: pathlib.Path, path: pathlib.Path) -> tuple[str, ...]:
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("lib", "main", "mod"):
        parts.pop()
    return tuple(parts)


def _without_tests(text: str) -> str:
    """The text without comments, strings and ``#[cfg(test)]`` items."""
    text = _STRING.sub('""', _COMMENT.sub("", text))
    out, i = [], 0
    for m in re.finditer(r"#\[cfg\(test\)\]", text):
        if m.start() < i:
            continue
        out.append(text[i : m.start()])
        j = m.end()
        brace, semi = text.find("{", j), text.find(";", j)
        if semi != -1 and (brace == -1 or semi < brace):
            i = semi + 1
            continue
        depth, k = 0, brace
        while k < len(text):
            depth += {"{": 1, "}": -1}.get(text[k], 0)
            k += 1
            if depth == 0:
                break
        i = k
    out.append(text[i:])
    return "".join(out)


def _use_paths(tree: str) -> list[list[str]]:
    """The paths of a ``use`` tree, as segment lists (``a::{b, c::d}``)."""
    tree = re.sub(r"\s+", "", tree)
    if "{" not in tree:
        return [tree.split(" as ")[0].split("::")]
    head, rest = tree.split("{", 1)
    inner = rest[: rest.rfind("}")]
    parts, depth, cur = [], 0, ""
    for ch in inner:
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
            continue
        depth += {"{": 1, "}": -1}.get(ch, 0)
        cur += ch
    parts.append(cur)
    prefix = [s for s in head.split("::") if s]
    return [prefix + p for part in parts if part for p in _use_paths(part)]


def _resolve(segments: list[str], here: tuple[str, ...], is_dir: bool, modules: set) -> tuple:
    base: list[str]
    if segments[0] == "crate":
        base, segments = [], segments[1:]
    else:
        base = list(here)
        while segments and segments[0] in ("super", "self"):
            if segments[0] == "super":
                base = base[:-1]
            segments = segments[1:]
    target = tuple(base)
    for s in segments:
        if target + (s,) in modules:
            target = target + (s,)
        else:
            break
    return target


def module_graph(src: pathlib.Path) -> dict[tuple, set]:
    files = {_module(src, p): p for p in _sources(src)}
    modules = set(files)
    graph: dict[tuple, set] = {m: set() for m in modules}
    for here, path in files.items():
        text = _without_tests(path.read_text(encoding="utf-8"))
        is_dir = path.name in ("lib.rs", "main.rs", "mod.rs")
        refs = [p for m in _USE.finditer(text) for p in _use_paths(m.group(1))]
        refs += [[m.group(1), *m.group(2).strip(":").split("::")] for m in _PATH.finditer(text)]
        for segs in refs:
            t = _resolve(segs, here, is_dir, modules)
            if t != here:
                graph[here].add(t)
        for m in _MOD.finditer(text):
            child = here + (m.group(1),)
            if child in modules:
                graph[here].add(child)
    return graph


def _cycle(graph: dict[tuple, set]) -> list | None:
    state: dict[tuple, int] = {}
    stack: list[tuple] = []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m) :] + [m]
            if m not in state:
                found = visit(m)
                if found:
                    return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            found = visit(n)
            if found:
                return found
    return None


def _name(m: tuple) -> str:
    return "::".join(("crate", *m))


@pytest.mark.parametrize("crate", [c for c, p in CRATES.items() if p.is_dir()])
def test_no_module_of_a_crate_refers_back_to_one_that_refers_to_it(crate):
    cycle = _cycle(module_graph(CRATES[crate]))
    assert cycle is None, f"{crate}: import cycle " + " -> ".join(map(_name, cycle))


def _function_lengths(text: str) -> list[tuple[str, int, int, str]]:
    """(name, first line, length, doc comment) of every function with a body."""
    lines = text.split("\n")
    out = []
    for m in _FN.finditer(text):
        start = text.count("\n", 0, m.start())
        indent = len(m.group(1))
        j = start
        while j < len(lines) and not lines[j].rstrip().endswith(("{", ";")):
            j += 1
        if j >= len(lines) or lines[j].rstrip().endswith(";"):
            continue
        k = j + 1
        while k < len(lines) and not (
            lines[k].startswith(" " * indent + "}")
            and len(lines[k]) - len(lines[k].lstrip()) == indent
        ):
            k += 1
        doc, d = [], start - 1
        while d >= 0 and lines[d].strip().startswith(("///", "#[")):
            doc.insert(0, lines[d])
            d -= 1
        out.append((m.group(2), start + 1, k - start + 1, "\n".join(doc)))
    return out


@pytest.mark.parametrize("crate", [c for c, p in CRATES.items() if p.is_dir()])
def test_no_file_or_function_is_too_long(crate):
    long_files, long_fns = [], []
    src = CRATES[crate]
    for path in _sources(src):
        text = path.read_text(encoding="utf-8")
        code = text.split("#[cfg(test)]\nmod tests {")[0]
        n = code.count("\n")
        rel = path.relative_to(ROOT)
        if n > MAX_FILE_LINES:
            long_files.append(f"{rel} ({n})")
        for name, line, length, doc in _function_lengths(code):
            if length > MAX_FUNCTION_LINES and WHOLE not in " ".join(doc.split()):
                long_fns.append(f"{rel}:{line} {name} ({length})")
    assert not long_files, "files over the limit: " + ", ".join(long_files)
    assert not long_fns, "functions over the limit: " + ", ".join(long_fns)


def test_the_checker_sees_a_cycle_and_a_long_function(tmp_path):
    src = tmp_path / "src"
    (src / "a").mkdir(parents=True)
    (src / "lib.rs").write_text("mod a;\nmod b;\n")
    (src / "a" / "mod.rs").write_text("mod c;\nuse crate::b::X;\n")
    (src / "a" / "c.rs").write_text("use super::Y;\n")
    (src / "b.rs").write_text("// use crate::a;\n#[cfg(test)]\nmod tests { use crate::a; }\n")
    graph = module_graph(src)
    assert ("b",) in graph[("a",)] and ("a",) not in graph[("b",)]
    assert _cycle(graph) == [("a",), ("a", "c"), ("a",)]
    body = "\n".join(["fn long() {"] + ["    x();"] * 90 + ["}"])
    assert _function_lengths(body)[0][2] == 92
