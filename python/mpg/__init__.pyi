# SPDX-License-Identifier: Apache-2.0
# Type stubs of the mpg module (checked against the module by python/tests/test_stubs.py).
import builtins
import os
from typing import Any, Mapping, Sequence, Union

import numpy as np
import numpy.typing as npt

from mpg import promp as promp

__version__: str

Path = Union[str, os.PathLike[str]]
Demonstrations = Union[Path, Sequence[Union[str, Sequence[str]]]]
Point = npt.ArrayLike

class Error(RuntimeError): ...

class CompileError(Error):
    diagnostics: list[tuple[str, int, int, str, str]]

class Unsatisfiable(Error):
    explanation: str

class RunError(Error): ...

class FileNotFoundError(Error, builtins.FileNotFoundError): ...

class Result:
    @property
    def ok(self) -> bool: ...
    @property
    def seed(self) -> int: ...
    @property
    def sequence(self) -> list[str]: ...
    @property
    def tree(self) -> dict[str, Any] | None: ...
    @property
    def tree_text(self) -> str: ...
    @property
    def tree_dot(self) -> str: ...
    @property
    def trajectory(self) -> dict[str, Any] | None: ...
    @property
    def explanation(self) -> str | None: ...
    @property
    def error(self) -> str | None: ...
    @property
    def json(self) -> str: ...
    @property
    def joint_trajectory(self) -> str | None: ...
    @property
    def speed_factor(self) -> float: ...

class Program:
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def library(self) -> str | None: ...
    @property
    def terminals(self) -> list[str]: ...
    @property
    def nonterminals(self) -> list[str]: ...
    @property
    def warnings(self) -> list[tuple[str, int, int, str, str]]: ...
    def format(self, comments: bool = True) -> str: ...
    def expand(self) -> str: ...
    def to_json(self, expand: bool = False) -> str: ...
    def to_dot(self) -> str: ...
    def parse(self, seqs: Demonstrations, trees: bool = False, threads: int = 0,
              allow_unknown: bool = False) -> dict[str, Any]: ...
    def sample(self, n: int = 10, seed: int = 0, max_depth: int = 10000) -> list[list[str]]: ...
    def fit(self, seqs: Demonstrations, tolerance: float = 1e-9, max_iterations: int = 200,
            floor: float = 1e-6, threads: int = 0) -> Program: ...
    def score(self, seqs: Demonstrations, prior: str = "description", fit: bool = False,
              eta_rules: float = 5.0, eta_productions: float = 2.0,
              eta_length: float = 3.0) -> dict[str, Any]: ...
    def run(self, library: promp.Library | Path | None = None, start: Point | None = None,
            targets: Mapping[str, Sequence[Point]] | None = None,
            viapoints: Sequence[Point] | None = None, params: Mapping[str, Any] | None = None,
            seed: int = 0, dt: float = 0.01, n_std: float = 2.0, free_end: bool = False,
            max_depth: int = 200, max_steps: int = 5000000, max_open: int = 1000000,
            best: bool = False, strict: bool = False, speed: float = 1.0,
            start_velocity: Point | None = None, start_acceleration: Point | None = None,
            current: str = "", done: Sequence[str] = (), rate: float | None = None,
            joints: str = "", limits: str = "", fit_limits: bool = False,
            joint_trajectory: bool = False) -> Result: ...
    def run_many(self, seeds: Sequence[int], library: promp.Library | Path | None = None,
                 start: Point | None = None,
                 targets: Mapping[str, Sequence[Point]] | None = None,
                 viapoints: Sequence[Point] | None = None,
                 params: Mapping[str, Any] | None = None, dt: float = 0.01, n_std: float = 2.0,
                 free_end: bool = False, max_depth: int = 200,
                 max_steps: int = 5000000, max_open: int = 1000000,
                 best: bool = False, strict: bool = False,
                 speed: float = 1.0, start_velocity: Point | None = None,
                 start_acceleration: Point | None = None, current: str = "",
                 done: Sequence[str] = ()) -> list[Result]: ...

def compile(source: Path, renormalize: bool = False, warnings_as_errors: bool = False) -> Program: ...
def read_demonstrations(path: Path) -> list[list[str]]: ...
def to_json(value: Any) -> Any: ...
def segment(recordings: Sequence[Path | npt.ArrayLike], dofs: Sequence[str] | None = None,
            output: Path | None = None,
            categories: Union[Path, Sequence[Mapping[str, Any]], None] = None,
            names: Path | None = None, seed: int = 1, basis: int = 10, basis_kind: str = "rbf",
            k_min: int = 1, k_max: int = 30) -> dict[str, Any]: ...
def induce(seqs: Demonstrations, library: promp.Library | Path | None = None, *,
           iterations: int = 400, seed: int = 1, chains: int | None = None,
           prior: str | None = None, eta_rules: float | None = None, eta_productions: float = 2.0,
           eta_length: float = 3.0, op_weights: str = "", mode: str = "default",
           chunk: str = "", schedule: str = "", t0: float | None = None,
           t_end: float | None = None, decay: float | None = None,
           hastings: bool = True, polish: bool = True,
           generalise: bool = True,
           frames: bool = True, tie_break: str = "", trace: bool = True, name: str = "induced",
           keywords: Mapping[str, Sequence[str]] = ..., library_path: Path | None = None,
           allow_unknown: bool = False, threads: int = 0,
           digits: int = 4, drop_outliers: bool = False) -> tuple[Program, dict[str, Any]]: ...
