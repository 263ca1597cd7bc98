# SPDX-License-Identifier: Apache-2.0
# Program.parse_many: NumPy columns with the numbers of Program.parse and of mpgc parse, closed
# forms on a tiny grammar, trees built on demand, and the GIL released while C++ works.
import math
import threading
import time

import numpy as np
import pytest

import mpg
from conftest import ROOT, cli_json

# S -> a S (0.3) | b (0.7): p(a^k b) = 0.3^k 0.7, one parse each.
CHAIN = "grammar chain\nterminal a, b\nstart S\nS -> a S (0.3)\n  | b (0.7)\n"


def test_parse_many_closed_form():
    r = mpg.compile(CHAIN).parse_many(["a a b", "b", "a b", "b", "a a"])
    ln3, ln7 = math.log(0.3), math.log(0.7)
    expected = [2 * ln3 + ln7, ln7, ln3 + ln7, ln7, -math.inf]
    assert len(r) == 5 and r.distinct == 4 and not r.all_ok
    assert r.log_likelihood.dtype == np.float64 and r.ok.dtype == np.bool_
    np.testing.assert_allclose(r.log_likelihood, expected, rtol=1e-12)
    assert r.ok.tolist() == [True, True, True, True, False]
    assert r.fail_position.tolist() == [-1, -1, -1, -1, 2]  # "a a" ends before S is complete
    assert r.parses.tolist() == [1, 1, 1, 1, 0]
    assert r.line.tolist() == [1, 2, 3, 4, 5]
    assert r.total_log_likelihood == -math.inf
    assert r.terminals(-1) == ["a", "a"]
    tree = r.tree(2)  # a b: S -> a S, S -> b
    assert tree["symbol"] == "S" and tree["probability"] == pytest.approx(0.3)
    assert [c["symbol"] for c in tree["children"]] == ["a", "S"]
    assert r.tree(4) is None
    with pytest.raises(IndexError):
        r[5]


def test_parse_many_is_parse_as_arrays(tictactoe):
    program = mpg.compile(tictactoe / "tictactoe.mpg")
    demos = tictactoe / "demos.txt"
    many = program.parse_many(demos)
    one = program.parse(demos, trees=True)
    theirs = cli_json("parse", tictactoe / "tictactoe.mpg", "--demos", demos)
    assert len(many) == one["demonstrations"] == len(theirs["sequences"])
    assert many.total_log_likelihood == one["log_likelihood"] == theirs["log_likelihood"]
    assert many.distinct == one["distinct"]
    for i, s in enumerate(one["sequences"]):
        assert many[i] == s
        assert many.log_likelihood[i] == s["log_likelihood"]
        assert many.viterbi_log_likelihood[i] == s["viterbi_log_likelihood"]
    # Each demonstration's line, counted here from the file: the lines that are not comments.
    lines = [n for n, text in enumerate(demos.read_text().splitlines(), 1)
             if text.strip() and not text.lstrip().startswith("#")]
    assert many.line.tolist() == lines


def test_parse_many_errors(tictactoe, tmp_path):
    program = mpg.compile(CHAIN)
    with pytest.raises(mpg.CompileError) as caught:
        program.parse_many(["a b", "a c"])
    assert caught.value.diagnostics[0][:3] == ("<demonstrations>", 2, 3)
    r = program.parse_many(["a b", "a c"], allow_unknown=True)
    assert r.ok.tolist() == [True, False] and r.fail_position.tolist() == [-1, 1]
    with pytest.raises(mpg.FileNotFoundError):
        program.parse_many(tmp_path / "missing.txt")
    with pytest.raises(ValueError, match="pass a list of them"):
        program.parse_many("a b")


def demonstrations_file(tmp_path, n):
    """n demonstrations sampled from the assembly grammar (seeded), one per line."""
    program = mpg.compile(ROOT / "examples" / "assembly" / "assembly.mpg")
    path = tmp_path / "many.txt"
    seqs = program.sample(2000, seed=11)
    path.write_text("".join(" ".join(seqs[i % len(seqs)]) + "\n" for i in range(n)))
    return program, path


def ticks_during(call):
    """Runs call() in this thread while another Python thread sleeps 1 ms at a time; returns
    (seconds of the call, ticks the other thread made during it, its longest gap in seconds)."""
    stamps, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            time.sleep(0.001)
            stamps.append(time.monotonic())

    ticker = threading.Thread(target=tick)
    ticker.start()
    time.sleep(0.05)
    t0 = time.monotonic()
    call()
    t1 = time.monotonic()
    stop.set()
    ticker.join()
    inside = [t0] + [t for t in stamps if t0 <= t <= t1] + [t1]
    return t1 - t0, len(inside) - 2, max(b - a for a, b in zip(inside, inside[1:]))


def test_parse_many_lets_other_threads_run(tmp_path):
    # With the GIL held through the call the other thread stops: checked by hand once, without
    # the gil_scoped_release in parse.cpp this test failed with 1 tick in a 0.69 s call (with it,
    # 589 ticks in 0.83 s, the longest gap 13 ms; load 11 on 2 cores).
    program, path = demonstrations_file(tmp_path, 120_000)
    seconds, ticks, gap = ticks_during(lambda: program.parse_many(path, threads=1))
    assert seconds > 0.2, "the call is too short to tell"
    assert ticks >= 20, (ticks, seconds)
    assert gap < 0.5 * seconds, (gap, seconds)
