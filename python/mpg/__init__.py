# SPDX-License-Identifier: Apache-2.0
"""mpg: compile, parse, induce and run movement primitive grammars (docs/python.md).

The names are those of the compiled extension mpg._mpg; mpg.promp holds the ProMP libraries.
"""
import difflib as _difflib
import functools as _functools
import inspect as _inspect
import math as _math
import sys as _sys

from mpg._mpg import (CompileError, Error, FileNotFoundError, ParseResults, Program, Result,
                      RunError, Unsatisfiable, __version__, compile, induce, promp,
                      read_demonstrations, segment)

_sys.modules[__name__ + ".promp"] = promp

__all__ = ["CompileError", "Error", "FileNotFoundError", "ParseResults", "Program", "Result",
           "RunError", "Unsatisfiable",
           "compile", "induce", "promp", "read_demonstrations", "segment", "to_json"]


def to_json(value):
    """A result (dicts, lists, NumPy arrays and scalars, -inf) as values json.dumps accepts:
    arrays become lists, NumPy scalars Python numbers, and a non-finite float None, as the
    `--json` of mpgc writes it (a Result becomes its `.json` object)."""
    import json
    if isinstance(value, Result):
        return json.loads(value.json)
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v) for v in value]
    if hasattr(value, "tolist"):  # a NumPy array or scalar
        return to_json(value.tolist())
    if isinstance(value, float) and not _math.isfinite(value):
        return None
    return value


class _Text:
    """A type or default value of a signature, shown as pybind11 wrote it."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return self.text


def _split_top_level(text):
    """The comma-separated items of `text`, ignoring commas inside brackets and quotes."""
    items, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == "," and depth == 0:
            items.append(text[start:i].strip())
            start = i + 1
    items.append(text[start:].strip())
    return [item for item in items if item]


def _signature(fn):
    """The inspect.Signature of a pybind11 function, from the first line of its docstring
    (`name(a: T, b: T = d, *, c: T = e) -> R`), and the docstring without that line; None
    for an overloaded function."""
    doc = fn.__doc__ or ""
    first, _, rest = doc.partition("\n")
    open_at = first.find("(")
    close_at = first.rfind(") -> ")
    if open_at < 0 or close_at < 0 or doc.startswith("Overloaded"):
        return None
    params, kind = [], _inspect.Parameter.POSITIONAL_OR_KEYWORD
    for item in _split_top_level(first[open_at + 1:close_at]):
        if item == "*":
            kind = _inspect.Parameter.KEYWORD_ONLY
            continue
        head, _, default = item.partition(" = ")
        name, _, annotation = head.partition(": ")
        params.append(_inspect.Parameter(
            name.strip(), kind,
            default=_Text(default) if default else _inspect.Parameter.empty,
            annotation=_Text(annotation) if annotation else _inspect.Parameter.empty))
    returns = _Text(first[close_at + len(") -> "):])
    return _inspect.Signature(params, return_annotation=returns), rest.lstrip("\n")


def _with_keyword_check(fn, qualname):
    """`fn` (a pybind11 function) behind a check of its keyword arguments: a misspelt one
    raises TypeError naming it and the closest parameter, instead of pybind11's dump of the
    whole signature. The wrapper has fn's signature, so help() shows the real parameters."""
    parsed = _signature(fn)
    if parsed is None:
        return fn
    signature, doc = parsed
    names = [p for p in signature.parameters if p != "self"]

    @_functools.wraps(fn, assigned=("__module__", "__name__"), updated=())
    def checked(*args, **kwargs):
        for key in kwargs:
            if key not in names:
                close = _difflib.get_close_matches(key, names, n=1)
                hint = (f"did you mean '{close[0]}'?" if close
                        else "its arguments are " + ", ".join(names))
                raise TypeError(f"{qualname}(): unknown keyword argument '{key}'; {hint}")
        return fn(*args, **kwargs)

    checked.__qualname__ = qualname
    checked.__doc__ = doc
    checked.__signature__ = signature
    return checked


def _check_keywords():
    """Puts every public function and method of mpg and mpg.promp behind _with_keyword_check."""
    for module, prefix in ((_sys.modules[__name__], ""), (promp, "promp.")):
        for name in list(vars(module)):
            value = getattr(module, name)
            if name.startswith("_"):
                continue
            if type(value).__name__ == "builtin_function_or_method":
                setattr(module, name, _with_keyword_check(value, prefix + name))
            elif isinstance(value, type) and value.__module__.startswith("mpg") and \
                    not issubclass(value, BaseException):
                for member, raw in list(vars(value).items()):
                    if member.startswith("_"):
                        continue
                    qualname = f"{prefix}{name}.{member}"
                    if isinstance(raw, staticmethod):
                        setattr(value, member,
                                staticmethod(_with_keyword_check(raw.__func__, qualname)))
                    elif type(raw).__name__ == "instancemethod":
                        setattr(value, member, _with_keyword_check(raw.__func__, qualname))


_check_keywords()
