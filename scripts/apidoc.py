"""Writes the API reference, docs/api.md, from the docstrings of the public
Python API of the installed hyperarm: ``python scripts/apidoc.py > docs/api.md``.

The docstrings of the compiled methods of :class:`hyperarm.Arm` are the
``///`` doc comments in ``crates/hyperarm-py/src/*.rs``. tests/test_apidoc.py
checks that docs/api.md is what this module writes.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import sys
from typing import Any, Callable, Iterable, Optional

COMMAND = "python scripts/apidoc.py > docs/api.md"

_ROLE = re.compile(r":(?:class|func|meth|mod|data|attr|exc|obj):`(~?)([^`]+)`")


def _md(doc: Optional[str]) -> str:
    """A docstring as Markdown: ``x`` -> `x`, :class:`~a.B` -> `B`."""
    if not doc:
        return ""
    text = inspect.cleandoc(doc)

    def role(m: re.Match) -> str:
        name = m.group(2)
        return f"`{name.rsplit('.', 1)[-1] if m.group(1) else name}`"

    text = _ROLE.sub(role, text)
    return text.replace("``", "`")


class _Text:
    """An annotation written as text (``from __future__ import annotations``)."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


def _call(qual: str, sig: str, width: int = 88) -> str:
    """``qual(sig)``, one parameter per line when it does not fit in ``width``."""
    if len(qual) + len(sig) <= width or not sig.startswith("("):
        return qual + sig
    close = _matching(sig)
    params, rest = sig[1:close], sig[close + 1 :]
    lines = [f"    {p}," for p in _split_params(params)]
    return qual + "(\n" + "\n".join(lines) + "\n)" + rest


def _matching(sig: str) -> int:
    depth = 0
    for i, ch in enumerate(sig):
        depth += ch in "([{"
        depth -= ch in ")]}"
        if depth == 0:
            return i
    return len(sig) - 1


def _split_params(params: str) -> list[str]:
    out, depth, quote, cur = [], 0, "", ""
    for ch in params:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "([{<":
            depth += 1
        elif ch in ")]}>":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
            continue
        cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def _signature(obj: Callable, drop_first: bool = False) -> str:
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return "(...)"
    params = list(sig.parameters.values())
    if drop_first and params and params[0].name in ("self", "cls"):
        params = params[1:]
    params = [
        p.replace(annotation=_Text(p.annotation)) if isinstance(p.annotation, str) else p
        for p in params
    ]
    ret = sig.return_annotation
    if isinstance(ret, str):
        ret = _Text(ret)
    return str(sig.replace(parameters=params, return_annotation=ret))


def _constant_docs(module) -> dict[str, str]:
    """The ``#:`` comments right above module-level assignments."""
    try:
        lines = inspect.getsource(module).splitlines()
    except (OSError, TypeError):
        return {}
    out: dict[str, str] = {}
    comment: list[str] = []
    for line in lines:
        if line.startswith("#:"):
            comment.append(line[2:].strip())
            continue
        m = re.match(r"([A-Za-z_][A-Za-z0-9_]*)\s*(?::[^=]*)?=", line)
        if m and comment:
            out[m.group(1)] = " ".join(comment)
        comment = []
    return out


def _value(v: Any) -> str:
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k!r}: {_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)) and len(v) > 8:
        return f"{type(v).__name__} of {len(v)}: " + ", ".join(repr(x) for x in v)
    return repr(v)


class _Writer:
    def __init__(self) -> None:
        self.parts: list[str] = []
        self.toc: list[tuple[int, str, str]] = []
        self.missing: list[str] = []
        self.anchors: set[str] = set()

    def add(self, text: str = "") -> None:
        self.parts.append(text)

    def heading(self, level: int, title: str, anchor: str) -> None:
        base, i = anchor, 1
        while anchor in self.anchors:  # e.g. paths.paper_arc and paths.PAPER_ARC
            i += 1
            anchor = f"{base}-{i}"
        self.anchors.add(anchor)
        self.toc.append((level, title, anchor))
        self.add(f'<a id="{anchor}"></a>\n')
        self.add(f"{'#' * level} {title}\n")

    def doc(self, name: str, doc: Optional[str]) -> None:
        text = _md(doc)
        if not text:
            self.missing.append(name)
            text = "*(no docstring)*"
        self.add(text + "\n")

    def function(self, qual: str, fn: Callable, level: int = 3, drop_first: bool = False) -> None:
        self.heading(level, f"`{qual}`", _anchor(qual))
        self.add(f"```python\n{_call(qual, _signature(fn, drop_first))}\n```\n")
        self.doc(qual, fn.__doc__)

    def constant(self, qual: str, value: Any, doc: Optional[str], level: int = 3) -> None:
        self.heading(level, f"`{qual}`", _anchor(qual))
        if isinstance(value, dict) and len(value) > 6:  # a table, one key a row
            self.doc(qual, doc)
            rows = [f"| `{k}` | `{v!r}` |" for k, v in value.items()]
            self.add("\n".join(["| key | value |", "|---|---|", *rows]) + "\n")
            return
        self.add(f"```python\n{qual} = {_value(value)}\n```\n")
        self.doc(qual, doc)

    def cls(
        self,
        qual: str,
        klass: type,
        members: Optional[Iterable[str]] = None,
        constructor: Optional[Callable] = None,
        fields: bool = False,
    ) -> None:
        self.heading(3, f"`{qual}`", _anchor(qual))
        init = constructor or klass
        sig = _signature(init, drop_first=constructor is not None)
        self.add(f"```python\n{_call(qual, sig)}\n```\n")
        self.doc(qual, klass.__doc__)
        if fields and dataclasses.is_dataclass(klass):
            names = ", ".join(f"`{f.name}`" for f in dataclasses.fields(klass))
            self.add(f"Fields: {names}.\n")
        names = sorted(members if members is not None else _public_members(klass))
        if dataclasses.is_dataclass(klass):  # fields with defaults are class attributes
            names = [n for n in names if n not in {f.name for f in dataclasses.fields(klass)}]
        props = [n for n in names if isinstance(inspect.getattr_static(klass, n), _PROPERTIES)]
        methods = [n for n in names if n not in props]
        ctors = [n for n in methods if isinstance(inspect.getattr_static(klass, n), classmethod)]
        methods = ctors + [n for n in methods if n not in ctors]
        short = qual.rsplit(".", 1)[-1]
        for n in props:
            attr = inspect.getattr_static(klass, n)
            self.heading(4, f"`{short}.{n}` (property)", _anchor(f"{qual}.{n}"))
            self.doc(f"{qual}.{n}", attr.__doc__)
        for n in methods:
            static = inspect.getattr_static(klass, n)
            fn = getattr(klass, n)
            is_cm = isinstance(static, classmethod)
            kind = " (classmethod)" if is_cm else ""
            self.heading(4, f"`{short}.{n}`{kind}", _anchor(f"{qual}.{n}"))
            sig = _signature(fn, drop_first=not is_cm)
            self.add(f"```python\n{_call(f'{short}.{n}', sig)}\n```\n")
            self.doc(f"{qual}.{n}", fn.__doc__)

    def text(self) -> str:
        toc = ["## Contents\n"]
        for level, title, anchor in self.toc:
            if level <= 3:
                indent = "  " * (level - 2)
                toc.append(f"{indent}- [{title}](#{anchor})")
        head = [
            "# API reference\n",
            "<!-- Generated by `" + COMMAND + "` from the docstrings; do not edit. -->\n",
            "The public Python API of hyperarm, from its docstrings. Units are SI "
            "(m, rad, s) unless a name ends in `_deg`; arrays are float64 numpy arrays, "
            "and the functions that take one configuration also take a batch with a "
            "leading dimension k. N is the number of segments, n_i the subsegments of "
            "segment i, k the number of nodes or of cables per segment. Equation "
            "numbers are the paper's. Regenerate with `" + COMMAND + "`.\n",
        ]
        body = "\n".join(head + toc + [""] + self.parts)
        return re.sub(r"\n{3,}", "\n\n", body).rstrip() + "\n"


_PROPERTIES = (property, type(type.__dict__["__name__"]))  # property, getset_descriptor


def _public_members(klass: type) -> list[str]:
    """Public attributes defined by the class or a hyperarm base (not by object)."""
    names = set()
    for base in klass.__mro__:
        if base is object or not base.__module__.startswith("hyperarm"):
            continue
        for n in vars(base):
            if not n.startswith("_"):
                names.add(n)
    return sorted(names)


def _anchor(qual: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", qual.lower()).strip("-")


def generate() -> tuple[str, list[str]]:
    """The text of docs/api.md, and the public names that have no docstring."""
    from hyperarm import config, paths, study
    from hyperarm.interop import export, urdf_import

    w = _Writer()
    _arm_section(w)
    _tracking_section(w)
    for title, anchor, module in (
        ("Paths: `hyperarm.paths`", "paths", paths),
        ("Export: `hyperarm.interop.export`", "export", export),
        ("URDF import: `hyperarm.interop.urdf_import`", "urdf-import", urdf_import),
        ("Design studies: `hyperarm.study`", "studies", study),
    ):
        _module_section(w, title, anchor, module)
    w.heading(2, "Task files: `hyperarm.config`", "task-files")
    w.add(_md(config.__doc__) + "\n")
    for name in ("load_task", "parse_task", "build_arm", "build_path", "solver_options"):
        w.function(f"hyperarm.config.{name}", getattr(config, name))
    w.cls("hyperarm.config.TaskFile", config.TaskFile, members=[], fields=True)
    _errors_section(w)
    return w.text(), w.missing


def _module_section(w: _Writer, title: str, anchor: str, module) -> None:
    """A section of every name in ``module.__all__``: classes, functions, constants."""
    w.heading(2, title, anchor)
    w.add(_md(module.__doc__) + "\n")
    consts = _constant_docs(module)
    for name in module.__all__:
        obj = getattr(module, name)
        qual = f"{module.__name__}.{name}"
        if inspect.isclass(obj):
            w.cls(qual, obj, fields=True)
        elif callable(obj):
            w.function(qual, obj)
        else:
            w.constant(qual, obj, consts.get(name))


def _arm_section(w: _Writer) -> None:
    import hyperarm

    w.heading(2, "The arm: `hyperarm.Arm`", "the-arm")
    w.cls("hyperarm.Arm", hyperarm.Arm, constructor=hyperarm.Arm.__new__)
    for name in ("MAX_SEGMENTS", "MAX_SUBSEGMENTS"):
        w.constant(
            f"hyperarm.{name}",
            getattr(hyperarm, name),
            "Largest number of segments of an arm."
            if name == "MAX_SEGMENTS"
            else "Largest number of subsegments of a segment.",
        )
    dt = hyperarm.DH_DTYPE
    fields = ", ".join(
        f"({n!r}, {dt[n].str.lstrip('<>|=')!r})"
        if dt[n].kind == "U"
        else f"({n!r}, {dt[n].name!r})"
        for n in dt.names
    )
    w.constant(
        "hyperarm.DH_DTYPE",
        _Text(f"np.dtype([{fields}])"),
        _constant_docs(sys.modules["hyperarm.arm"]).get("DH_DTYPE"),
    )


def _tracking_section(w: _Writer) -> None:
    import hyperarm
    from hyperarm import results, tracking

    w.heading(2, "Tracking: `hyperarm.track`", "tracking")
    w.add(_md(tracking.__doc__) + "\n")
    w.function("hyperarm.track", hyperarm.track)
    consts = _constant_docs(tracking)
    w.constant("hyperarm.tracking.DEFAULTS", tracking.DEFAULTS, consts.get("DEFAULTS"))
    w.cls("hyperarm.TrackResult", hyperarm.TrackResult, fields=True)
    w.cls("hyperarm.Tracker", hyperarm.Tracker)
    w.cls("hyperarm.tracking.Failure", tracking.Failure, members=[], fields=True)
    w.constant(
        "hyperarm.tracking.TRAJECTORY_COLUMNS",
        tracking.TRAJECTORY_COLUMNS,
        _constant_docs(results).get("TRAJECTORY_COLUMNS"),
    )


def _errors_section(w: _Writer) -> None:
    from hyperarm import errors

    w.heading(2, "Errors", "errors")
    w.add(_md(errors.__doc__) + "\n")
    for name in errors.__all__:
        klass = getattr(errors, name)
        bases = ", ".join(
            f"`{b.__name__}`"
            for b in klass.__bases__
            if b is not Exception or name == "HyperarmError"
        )
        w.heading(3, f"`hyperarm.{name}`", _anchor(f"hyperarm.{name}"))
        w.add(f"Derives from {bases}.\n")
        w.doc(f"hyperarm.{name}", klass.__doc__)


def main(argv: Optional[list[str]] = None) -> int:
    text, missing = generate()
    sys.stdout.write(text)
    for name in missing:
        print(f"scripts/apidoc.py: warning: {name} has no docstring", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
