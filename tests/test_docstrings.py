"""One docstring style for the public API (Google style: what docs/api.md renders with mkdocstrings).

For every function and class in ``admsel.__all__``, every public method and property of those
classes that is defined in admsel, and every public function of a module in ``admsel.__all__``
(``admsel.summaries``):

* a docstring with a one-line summary (a first line, then a blank line or nothing);
* ``Args:`` naming every parameter other than self/cls (``*args`` and ``**kw`` included), and no
  name that is not a parameter; for a class, the parameters of its ``__init__`` (defined in admsel;
  an exception class that keeps its base's takes just the message), and for a dataclass its fields,
  which its ``Attributes:`` section documents;
* ``Returns:`` where the return annotation is neither absent nor None (not for properties and
  classes);
* every exception a ``Raises:`` section names is an exception class the function can see.

Dataclass-generated methods and methods inherited from outside admsel are not checked.
"""

from __future__ import annotations

import builtins
import dataclasses
import inspect
import re
import sys
import types

import pytest

import admsel
import admsel.errors

SECTION = re.compile(r"^(Args|Arguments|Attributes|Returns|Raises|Yields|Examples?|Notes?|Warnings?):\s*$")
ENTRY = re.compile(r"^(\*{0,2}\w+)(?:\s*\(.*\))?\s*:")


def sections(doc: str) -> dict[str, list[str]]:
    """The Google sections of a docstring: title -> the names its entries start with (stars stripped)."""
    out: dict[str, list[str]] = {}
    lines = inspect.cleandoc(doc).splitlines()
    i = 0
    while i < len(lines):
        m = SECTION.match(lines[i])
        if not m:
            i += 1
            continue
        names: list[str] = []
        out[m.group(1)] = names
        i += 1
        indent = None
        while i < len(lines) and (not lines[i].strip() or lines[i].startswith(" ")):
            line = lines[i]
            if line.strip():
                depth = len(line) - len(line.lstrip())
                indent = depth if indent is None else indent
                if depth == indent:
                    e = ENTRY.match(line.strip())
                    names.append(e.group(1).lstrip("*") if e else "")
            i += 1
    return out


def generated(fn) -> bool:
    """A method that ``dataclasses`` wrote (its code has no file)."""
    code = getattr(fn, "__code__", None)
    return code is not None and code.co_filename.startswith("<")


def ours(fn) -> bool:
    return (getattr(fn, "__module__", None) or "").split(".")[0] == "admsel" and not generated(fn)


def params(fn) -> list[str]:
    """The parameters a docstring must name: all but self/cls, stars stripped."""
    return [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]


def returns_something(fn) -> bool:
    ann = inspect.signature(fn).return_annotation
    return ann is not inspect.Signature.empty and ann not in (None, "None")


def raises_known(doc: str, namespace: dict) -> list[str]:
    """Names in ``Raises:`` that are not exception classes of ``namespace``, :mod:`admsel.errors` or the builtins."""
    bad = []
    for name in sections(doc).get("Raises", []):
        exc = {**vars(builtins), **vars(admsel.errors), **namespace}.get(name)
        if not (isinstance(exc, type) and issubclass(exc, BaseException)):
            bad.append(name)
    return bad


def summary_problems(doc: str | None) -> list[str]:
    if not doc or not doc.strip():
        return ["no docstring"]
    lines = inspect.cleandoc(doc).splitlines()
    if len(lines) > 1 and lines[1].strip():
        return ["the summary is not one line (no blank line after the first)"]
    return []


def args_problems(doc: str, names: list[str], title: str = "Args") -> list[str]:
    if not names:
        return []
    sec = sections(doc)
    if title not in sec:
        return [f"no {title}: section (parameters {', '.join(names)})"]
    out = [f"{title}: does not document {n!r}" for n in names if n not in sec[title]]
    if title == "Args":
        out += [f"Args: names {n!r}, which is not a parameter" for n in sec[title] if n not in names]
    return out


def function_problems(fn, namespace: dict) -> list[str]:
    doc = inspect.getdoc(fn) if fn.__doc__ else None
    out = summary_problems(doc)
    if out:
        return out
    out += args_problems(doc, params(fn))
    if returns_something(fn) and "Returns" not in sections(doc):
        out.append(f"no Returns: section (returns {inspect.signature(fn).return_annotation})")
    out += [f"Raises: {n!r} is not an exception class" for n in raises_known(doc, namespace)]
    return out


def init_owner(cls: type) -> type:
    return next(k for k in cls.__mro__ if "__init__" in vars(k))


def class_problems(cls: type) -> list[str]:
    doc = cls.__doc__
    out = summary_problems(doc)
    if out:
        return out
    if dataclasses.is_dataclass(cls):
        out += args_problems(doc, [f.name for f in dataclasses.fields(cls) if f.init], "Attributes")
    else:
        owner = init_owner(cls)
        if owner.__module__.split(".")[0] == "admsel":
            out += args_problems(doc, params(vars(owner)["__init__"]))
    out += [f"Raises: {n!r} is not an exception class" for n in raises_known(doc, vars(sys.modules[cls.__module__]))]
    return out


def members(cls: type):
    """``(name, kind, function)`` of the public methods and properties of a class that admsel defines."""
    for name in sorted(dir(cls)):
        if name.startswith("_"):
            continue
        raw = inspect.getattr_static(cls, name)
        if isinstance(raw, property):
            if raw.fget is not None and ours(raw.fget):
                yield name, "property", raw.fget
        elif isinstance(raw, (staticmethod, classmethod)):
            if ours(raw.__func__):
                yield name, "method", raw.__func__
        elif inspect.isfunction(raw) and ours(raw):
            yield name, "method", raw


def api_items():
    """``(dotted name, kind, object)`` of everything the docstring style covers."""
    for name in admsel.__all__:
        obj = getattr(admsel, name)
        if inspect.isclass(obj):
            yield f"admsel.{name}", "class", obj
            for m, kind, fn in members(obj):
                yield f"admsel.{name}.{m}", kind, fn
        elif inspect.isfunction(obj):
            yield f"admsel.{name}", "function", obj
        elif isinstance(obj, types.ModuleType):
            for m, fn in inspect.getmembers(obj, inspect.isfunction):
                if not m.startswith("_") and fn.__module__ == obj.__name__:
                    yield f"admsel.{name}.{m}", "function", fn


ITEMS = list(api_items())


def problems(kind: str, obj) -> list[str]:
    if kind == "class":
        return class_problems(obj)
    if kind == "property":
        return summary_problems(obj.__doc__)
    return function_problems(obj, obj.__globals__)


@pytest.mark.parametrize("name,kind,obj", ITEMS, ids=[i[0] for i in ITEMS])
def test_google_docstring(name, kind, obj):
    assert problems(kind, obj) == [], f"{name}: " + "; ".join(problems(kind, obj))


def test_the_items_cover_the_api():
    names = {i[0] for i in ITEMS}
    assert {"admsel.Problem", "admsel.Problem.solve", "admsel.Result.status", "admsel.Result.to_dict",
            "admsel.Instant.build", "admsel.Guarantee.verify", "admsel.verify", "admsel.from_flags",
            "admsel.MujocoSettings.as_dict", "admsel.summaries.solve_summary", "admsel.SpecError"} <= names
    assert not any(n.rsplit(".", 1)[-1].startswith("_") for n in names)  # no dunders, no dataclass methods


def test_the_check_can_fail():
    def no_sections(x: int, *args, **kw) -> int:
        """A summary only."""
        return x

    def wrong_name(x: int) -> None:
        """A summary.

        Args:
            y: not the parameter.

        Raises:
            NoSuchError: not an exception.
        """

    def two_line_summary() -> None:
        """A summary that
        runs on."""

    @dataclasses.dataclass
    class Fields:
        """Fields without Attributes:."""

        a: int = 0

    assert function_problems(no_sections, {}) == ["no Args: section (parameters x, args, kw)",
                                                  "no Returns: section (returns int)"]
    assert function_problems(wrong_name, {}) == ["Args: does not document 'x'",
                                                 "Args: names 'y', which is not a parameter",
                                                 "Raises: 'NoSuchError' is not an exception class"]
    assert function_problems(two_line_summary, {}) != []
    assert class_problems(Fields) == ["no Attributes: section (parameters a)"]
    assert summary_problems(None) == ["no docstring"]
