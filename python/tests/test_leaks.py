# SPDX-License-Identifier: Apache-2.0
# Error paths leak nothing: each one (compile errors, a missing or malformed file, a bad library,
# an unsatisfiable run, a failed run, bad arguments) is run thousands of times, and after a
# warm-up batch (one-time caches: imports, interned strings, the allocator's arenas) a second
# batch of the same size must leave the process flat: its resident memory (C++ and Python
# allocations alike, from /proc/self/statm) grows by at most RSS_BOUND, and the blocks Python's
# allocator holds (sys.getallocatedblocks(), which counts every live Python object) by at most
# BLOCKS_BOUND. A leak of LEAK_CAUGHT bytes or one Python object per call fails both bounds.
# Under ASan (MPG_SANITIZED, python/tests/CMakeLists.txt) freed memory waits in its quarantine,
# so the RSS is no measure: each path is taken SANITIZED_CALLS times, and LeakSanitizer reports
# at exit what C++ allocated and did not free.
import os
import sys
import time

import numpy as np
import pytest

import mpg
from conftest import TICTACTOE

RSS_BOUND = 256 * 1024   # bytes over the measured batch
BLOCKS_BOUND = 200       # Python allocator blocks over the measured batch
MIN_CALLS = 1000         # calls per batch: at least this many, more for fast paths
BATCH_SECONDS = 0.5      # the time a batch is sized for
LEAK_CAUGHT = RSS_BOUND // MIN_CALLS + 1  # bytes per call a batch of MIN_CALLS detects
SANITIZED = os.environ.get("MPG_SANITIZED") == "1"
SANITIZED_CALLS = 20


def resident_bytes():
    """The process's resident set size, in bytes (/proc/self/statm, field 2, in pages)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.fixture(scope="module")
def paths(tmp_path_factory):
    """Every error path: name -> (the exception it must raise, a call that takes it)."""
    tmp = tmp_path_factory.mktemp("leaks")
    bad_json = tmp / "bad.json"
    bad_json.write_text("{ not json")
    lib = mpg.promp.Library.load(TICTACTOE / "tictactoe.promp.json")
    program = mpg.compile(TICTACTOE / "tictactoe.mpg")
    end = {name: lib[name].mean([1.0])[0] for name in lib.names}
    targets = {"stone": [end["pick_far"]], "field": [end["place_left"]]}
    far = np.array([2.5, 0.3, 0, -1.5, 0, 1.8, 0.8, 0.8])  # no primitive reaches it
    chain = mpg.compile("grammar chain\nterminal a, b\nstart S\nS -> a S (0.3)\n  | b (0.7)\n")
    home = lib["home"]
    return {
        "compile: undefined symbol": (mpg.CompileError, lambda: mpg.compile(
            "grammar g\nterminal a, b\nstart S\nS -> a T (1.0)\n")),
        "compile: syntax error": (mpg.CompileError, lambda: mpg.compile("grammar g\nstart S\nS -> (1.0)\n")),
        "compile: missing file": (mpg.Error, lambda: mpg.compile(tmp / "missing.mpg")),
        "compile: not a str": (TypeError, lambda: mpg.compile(42)),
        "parse: not in the grammar": (mpg.CompileError, lambda: chain.parse(["a b", "a c"])),
        "fit: not in the language": (mpg.Error, lambda: chain.fit(["a a"])),
        "score: unknown prior": (ValueError, lambda: chain.score(["b"], prior="nope")),
        "library: malformed": (mpg.Error, lambda: mpg.promp.Library.load(bad_json)),
        "library: missing": (mpg.Error, lambda: mpg.promp.Library.load(tmp / "missing.json")),
        "library: no primitive": (KeyError, lambda: lib["nope"]),
        "promp: bad shape": (ValueError, lambda: mpg.promp.learn({"a": [np.zeros((5, 3))]}, lib.dofs)),
        "promp: bad condition": (mpg.Error, lambda: home.condition(0.5, np.zeros(3))),
        "run: bad library": (mpg.Error, lambda: program.run(bad_json, start=end["home"], targets=targets)),
        "run: unsatisfiable": (mpg.Unsatisfiable, lambda: program.run(
            lib, start=end["home"], targets={"stone": [end["pick_far"]], "field": [far]})),
        "run: step budget": (mpg.RunError, lambda: program.run(lib, start=end["home"], targets=targets,
                                                               max_steps=3)),
        "run: bad start": (ValueError, lambda: program.run(lib, start=np.zeros(3), targets=targets)),
        "run: unknown parameter": (ValueError, lambda: program.run(lib, start=end["home"], targets=targets,
                                                                   params={"nope": 1})),
        "induce: bad option": (ValueError, lambda: mpg.induce(TICTACTOE / "demos.txt", mode="fast")),
        "induce: missing library": (mpg.Error, lambda: mpg.induce(TICTACTOE / "demos.txt",
                                                                TICTACTOE / "missing.promp.json")),
    }


def take(path, calls):
    """Runs the error path `calls` times; each call must raise its exception."""
    error, call = path
    for _ in range(calls):
        with pytest.raises(error):
            call()


PATH_NAMES = ["compile: undefined symbol", "compile: syntax error", "compile: missing file",
              "compile: not a str", "parse: not in the grammar", "fit: not in the language",
              "score: unknown prior", "library: malformed", "library: missing",
              "library: no primitive", "promp: bad shape", "promp: bad condition",
              "run: bad library", "run: unsatisfiable", "run: step budget", "run: bad start",
              "run: unknown parameter", "induce: bad option", "induce: missing library"]


def test_every_path_is_listed(paths):
    assert sorted(PATH_NAMES) == sorted(paths)


@pytest.mark.parametrize("name", PATH_NAMES)
def test_error_path_leaks_nothing(paths, name):
    path = paths[name]
    if SANITIZED:
        take(path, SANITIZED_CALLS)
        return
    start = time.perf_counter()
    take(path, 20)
    per_call = (time.perf_counter() - start) / 20
    calls = max(MIN_CALLS, int(BATCH_SECONDS / per_call))
    take(path, calls)  # warm-up
    rss, blocks = resident_bytes(), sys.getallocatedblocks()
    take(path, calls)
    rss_growth, blocks_growth = resident_bytes() - rss, sys.getallocatedblocks() - blocks
    assert rss_growth <= RSS_BOUND and blocks_growth <= BLOCKS_BOUND, \
        f"{name}: {calls} calls grew the RSS by {rss_growth} bytes and left {blocks_growth} more " \
        "Python allocator blocks"
    assert LEAK_CAUGHT * calls > RSS_BOUND and calls > BLOCKS_BOUND  # the bounds can catch a leak
