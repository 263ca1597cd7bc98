# SPDX-License-Identifier: Apache-2.0
"""mpg: compile, parse, induce and run movement primitive grammars (docs/python.md).

The names are those of the compiled extension mpg._mpg; mpg.promp holds the ProMP libraries.
"""
import math as _math
import sys as _sys

from mpg._mpg import (CompileError, Error, FileNotFoundError, Program, Result, RunError,
                      Unsatisfiable, __version__, compile, induce, promp, read_demonstrations,
                      segment)

_sys.modules[__name__ + ".promp"] = promp

__all__ = ["CompileError", "Error", "FileNotFoundError", "Program", "Result", "RunError",
           "Unsatisfiable",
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
