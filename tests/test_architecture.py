"""The shape of the Python package, checked from its sources.

- the modules of ``hyperarm`` import one another without a cycle (module-level
  and function-level imports, ``TYPE_CHECKING`` blocks included);
- no source file is over :data:`MAX_FILE_LINES` lines and no function or
  method over :data:`MAX_FUNCTION_LINES`;
- the sources, tests and docs point to no file outside the repository and to
  no tracker entry: what a reader needs is in docs/.
"""

from __future__ import annotations

import ast
import importlib.util
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "hyperarm"

MAX_FILE_LINES = 800
MAX_FUNCTION_LINES = 80

#: Deprecated module paths kept for old code; each only re-exports a newer module.
DEPRECATED_ALIASES = {
    "hyperarm.animate",
    "hyperarm.export",
    "hyperarm.plots",
    "hyperarm.urdf_import",
    "hyperarm.viewer",
}

# built from parts so that this file does not match itself
_MISSING_FILE = "NOT" + "ES.md"
_FORBIDDEN = re.compile(r"\bNOT" + r"ES\b|[Ii]ssue" + r" [0-9]")


def _python_sources() -> list[pathlib.Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _module_name(path: pathlib.Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    """The absolute module name of ``from <node.module> import ...`` in ``module``."""
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if not is_package:
        base.pop()
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def import_graph() -> dict[str, set[str]]:
    """Module -> the ``hyperarm`` modules it imports, wherever the import stands."""
    sources = {_module_name(p): p for p in _python_sources()}
    compiled = {_module_name(p.with_suffix(".py")) for p in PACKAGE.rglob("*.pyi")}
    known = set(sources) | compiled
    graph: dict[str, set[str]] = {}
    for module, path in sources.items():
        if module in DEPRECATED_ALIASES:
            continue
        targets: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(module, path.name == "__init__.py", node)
                names = [
                    f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names
                ]
            else:
                continue
            for name in names:
                # "import hyperarm.a.b" names hyperarm.a.b; fall back to the nearest package
                while name and name not in known:
                    name = name.rpartition(".")[0]
                if name and name != module:
                    targets.add(name)
        graph[module] = targets
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle per strongly connected component of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(_cycle_through(graph, set(component)))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _cycle_through(graph: dict[str, set[str]], component: set[str]) -> list[str]:
    """A closed path inside one strongly connected component."""
    start = min(component)
    path, seen = [start], {start}
    while True:
        nxt = sorted(w for w in graph[path[-1]] if w in component)
        back = [w for w in nxt if w in seen]
        if back:
            return path[path.index(back[0]) :] + [back[0]]
        path.append(nxt[0])
        seen.add(nxt[0])


def test_the_import_graph_has_no_cycle():
    graph = import_graph()
    assert "hyperarm.tracking" in graph and "hyperarm.arm" in graph["hyperarm.tracking"]
    cycles = [" -> ".join(c) for c in _cycles(graph)]
    assert not cycles, "import cycles (one per group of modules that import one another):\n" + (
        "\n".join(cycles)
    )


def test_the_formats_know_no_class_above_them():
    """results.py takes a TrackResult by its fields; interop/ is given the Arm class."""
    graph = import_graph()
    assert "hyperarm.tracking" not in graph["hyperarm.results"]
    for module in ("hyperarm.interop", "hyperarm.interop.export", "hyperarm.interop.urdf_import"):
        assert "hyperarm.arm" not in graph[module], module


def test_no_module_imports_a_deprecated_path():
    users = {m: sorted(t & DEPRECATED_ALIASES) for m, t in import_graph().items()}
    users = {m: t for m, t in users.items() if t}
    assert not users, f"modules importing deprecated paths: {users}"
    for name in DEPRECATED_ALIASES:  # each still exists, and only re-exports
        path = PACKAGE / f"{name.rpartition('.')[2]}.py"
        assert path.is_file() and len(path.read_text(encoding="utf-8").splitlines()) <= 40, name


def test_the_cycle_finder_reports_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set()}
    assert _cycles(graph) == [["a", "b", "c", "a"]]


def test_no_file_or_function_is_too_long():
    too_long = []
    for path in _python_sources():
        text = path.read_text(encoding="utf-8")
        where = path.relative_to(ROOT)
        lines = len(text.splitlines())
        if lines > MAX_FILE_LINES:
            too_long.append(f"{where}: {lines} lines (at most {MAX_FILE_LINES})")
        for node in ast.walk(ast.parse(text, str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    too_long.append(
                        f"{where}:{node.lineno}: {node.name}() {n} lines "
                        f"(at most {MAX_FUNCTION_LINES})"
                    )
    assert not too_long, "\n".join(too_long)


def _text_files():
    for top in ("python", "tests", "docs", "crates", "scripts", "fuzz", "examples"):
        for p in sorted((ROOT / top).rglob("*")):
            skip = {"__pycache__", "target", "corpus", "artifacts"}
            if p.is_file() and not skip & set(p.parts):
                yield p
    yield ROOT / "README.md"


def test_no_reference_to_missing_notes_or_tracker_entries():
    found = []
    for path in _text_files():
        data = path.read_bytes()
        if b"\0" in data:  # pictures, the compiled extension
            continue
        for i, line in enumerate(data.decode("utf-8", "replace").splitlines(), start=1):
            if _FORBIDDEN.search(line):
                found.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not found, (
        f"references to {_MISSING_FILE} or to tracker entries; state the fact in docs/ "
        "and point there:\n" + "\n".join(found)
    )


def _layout():
    spec = importlib.util.spec_from_file_location("layout", ROOT / "scripts" / "layout.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_documented_file_list_is_the_file_list():
    layout = _layout()
    text = layout.DOC.read_text(encoding="utf-8")
    assert layout.updated(text) == text, f"docs/architecture.md is stale: run `{layout.COMMAND}`"


def test_every_source_file_says_what_it_is():
    layout = _layout()
    silent = [str(p.relative_to(ROOT)) for p in layout.files() if not layout.summary(p)]
    assert not silent, "files without a module doc: " + ", ".join(silent)
