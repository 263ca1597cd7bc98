# SPDX-License-Identifier: Apache-2.0
"""mpg: compile, parse, induce and run movement primitive grammars (docs/python.md).

The names are those of the compiled extension mpg._mpg; mpg.promp holds the ProMP libraries.
"""
import sys as _sys

from mpg._mpg import (CompileError, Error, FileNotFoundError, Program, Result, RunError,
                      Unsatisfiable, __version__, compile, induce, promp, read_demonstrations,
                      segment)

_sys.modules[__name__ + ".promp"] = promp

__all__ = ["CompileError", "Error", "FileNotFoundError", "Program", "Result", "RunError",
           "Unsatisfiable",
           "compile", "induce", "promp", "read_demonstrations", "segment"]
