# SPDX-License-Identifier: Apache-2.0
# mpg.induce against mpgc induce on the tic-tac-toe demonstrations: the same grammar, the same
# scores and the same trace (as NumPy arrays and as the CLI's CSV).
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import mpg
from conftest import cli, cli_json

SMALL = dict(iterations=30, chains=2, seed=5)
SMALL_ARGS = ["--iterations", 30, "--chains", 2, "--seed", 5]


def test_induce_matches_cli(tictactoe, tmp_path):
    demos = tictactoe / "demos.txt"
    out, trace = tmp_path / "small.mpg", tmp_path / "trace.csv"
    theirs = cli_json("induce", "--demos", demos, "-o", out, "--trace", trace, *SMALL_ARGS)
    program, report = mpg.induce(demos, name="small", **SMALL)
    assert program.format() == out.read_text()
    for key in ("log_likelihood", "log_prior", "log_posterior", "iterations", "proposals",
                "accepted", "best_chain", "best_iteration", "rules", "productions",
                "polish_steps", "prior", "chains", "polish_budget_exhausted"):
        assert report[key] == theirs[key], key
    # iterations is per chain, as asked; proposals are over both chains.
    assert (report["iterations"], report["proposals"]) == (30, 60)
    assert report["log_priors"] == theirs["log_priors"]
    csv = np.genfromtxt(trace, delimiter=",", names=True, dtype=None, encoding="utf-8")
    t = report["trace"]
    assert len(t["chain"]) == len(csv)
    assert (t["phase"] == "mcmc").sum() == 2 * (30 + 1)
    assert list(t["phase"]) == list(csv["phase"])
    assert np.array_equal(t["chain"], csv["chain"])
    assert np.array_equal(t["iteration"], csv["iteration"])
    assert list(t["operator"]) == list(csv["operator"])
    for col in ("temperature", "log_likelihood", "log_posterior", "current_log_posterior"):
        np.testing.assert_allclose(t[col], csv[col], rtol=1e-9, equal_nan=True, err_msg=col)


def test_induced_grammar_generates_the_demonstrations(tictactoe):
    demos = mpg.read_demonstrations(tictactoe / "demos.txt")
    # With 15 significant digits the printed probabilities are the estimate's.
    program, report = mpg.induce(demos, digits=15, **SMALL)
    parsed = program.parse(demos)
    assert parsed["ok"]
    assert parsed["log_likelihood"] == pytest.approx(report["log_likelihood"], rel=1e-9)
    # With the default 4 they are rounded: each rule's multiples of 1e-4 sum to 1, and the
    # rounded grammar refits to the estimate's likelihood.
    rounded, _ = mpg.induce(demos, **SMALL)
    assert rounded.parse(demos)["ok"]
    assert rounded.fit(demos).parse(demos)["log_likelihood"] == pytest.approx(
        report["log_likelihood"], abs=1e-3)
    with pytest.raises(ValueError, match="digits"):
        mpg.induce(demos, digits=0)


def test_outliers_are_reported_and_dropped(tmp_path):
    clean = ["pick close place open home".split()] * 6 + ["pick close put open home".split()] * 5
    bad = "pick close place home open home".split()
    _, report = mpg.induce(clean + [bad], **SMALL)
    assert [o["sequence"] for o in report["outliers"]] == [bad]
    assert report["outliers"][0]["demonstration"] == len(clean)
    assert report["outliers"][0]["log_p_without"] < report["outliers"][0]["log_chance"]
    assert not report["outliers_dropped"]
    dropped, again = mpg.induce(clean + [bad], drop_outliers=True, **SMALL)
    alone, _ = mpg.induce(clean, **SMALL)
    assert again["outliers_dropped"]
    assert dropped.format() == alone.format()


def test_induce_with_library_matches_cli(tictactoe, tmp_path):
    demos, lib = tictactoe / "demos.txt", tictactoe / "tictactoe.promp.json"
    theirs = cli_json("induce", "--demos", demos, "--library", lib, "-o", tmp_path / "g.mpg",
                      *SMALL_ARGS)
    program, report = mpg.induce(demos, mpg.promp.Library.load(lib), **SMALL)
    assert report["log_posterior"] == theirs["log_posterior"]
    assert report["unmatched"] == []
    assert "use sequencing" in program.format()


def test_induce_errors_raise(tictactoe):
    demos = tictactoe / "demos.txt"
    for bad in (dict(mode="fast"), dict(prior="nope"), dict(chunk="x"), dict(schedule="x"),
                dict(tie_break="x"), dict(t0=0.0), dict(chains=0), dict(iterations=-1),
                dict(op_weights="merge=-1"), dict(decay=0.0), dict(decay=1.5)):
        with pytest.raises(ValueError):
            mpg.induce(demos, **bad)
    with pytest.raises(ValueError, match="no demonstrations"):
        mpg.induce([])
    with pytest.raises(ValueError, match="library"):
        mpg.induce(demos, keywords={"pick_far": ["stone"]}, iterations=1, chains=1)
    with pytest.raises(ValueError, match="not a terminal"):
        mpg.induce(demos, tictactoe / "tictactoe.promp.json", keywords={"nope": ["stone"]},
                   iterations=1, chains=1)
    with pytest.raises(mpg.Error):
        mpg.induce(demos, tictactoe / "missing.promp.json")


def test_induce_refuses_words_the_library_lacks_as_the_cli_does(tictactoe, tmp_path):
    lib = tictactoe / "tictactoe.promp.json"
    lines = (tictactoe / "demos.txt").read_text().splitlines(keepends=True)
    first = next(i for i, line in enumerate(lines) if "place_right" in line)
    lines[first] = lines[first].replace("place_right", "place_rihgt", 1)
    typo = tmp_path / "typo.txt"
    typo.write_text("".join(lines))
    theirs = cli("induce", "--demos", typo, "--library", lib, "-o", tmp_path / "g.mpg",
                 *SMALL_ARGS, check=False)
    assert theirs.returncode == 1
    with pytest.raises(mpg.CompileError) as caught:
        mpg.induce(typo, lib, **SMALL)
    assert str(caught.value) == theirs.stderr.rstrip("\n")
    col = lines[first].index("place_rihgt") + 1
    assert caught.value.diagnostics[0][:4] == (str(typo), first + 1, col, "error")
    assert "did you mean 'place_right'?" in caught.value.diagnostics[0][4]
    program, report = mpg.induce(typo, lib, allow_unknown=True, **SMALL)
    assert report["unmatched"] == ["place_rihgt"]
    assert "place_rihgt" in program.format()


def test_induce_releases_the_gil(tictactoe):
    # While induce runs in a thread, this thread keeps running: the longest pause between two
    # of its steps is a small part of the call (with the GIL held it would be all of it). Under
    # ASan the search runs many times slower, so fewer iterations make a call of a few seconds
    # in both (measured 1.5 s under ASan and 3 s in Release; 40,000 took 135 s under ASan).
    import threading
    import time
    demos = mpg.read_demonstrations(tictactoe / "demos.txt")
    done = threading.Event()
    span = {}
    iterations = 1000 if os.environ.get("MPG_SANITIZED") == "1" else 5000

    def work():
        span["start"] = time.monotonic()
        mpg.induce(demos, iterations=iterations, chains=8, seed=2)
        span["end"] = time.monotonic()
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    last, longest = time.monotonic(), 0.0
    while not done.is_set():
        now = time.monotonic()
        longest, last = max(longest, now - last), now
    worker.join()
    duration = span["end"] - span["start"]
    assert duration > 0.2, "the call is too short to tell"
    assert longest < 0.5 * duration, (longest, duration)


def test_a_bad_name_is_refused_before_the_search(tictactoe):
    # With 10^9 iterations the search would run for hours: the name is checked first.
    for name in ("my-grammar", "1st", "grammar", ""):
        with pytest.raises(ValueError, match="is not a grammar name"):
            mpg.induce(tictactoe / "demos.txt", name=name, iterations=10**9)


def test_ctrl_c_stops_a_long_induction(tictactoe):
    # 10^7 iterations would take hours; SIGINT after 1 s raises KeyboardInterrupt within moments
    # (each chain stops at its next iteration and the polish is skipped).
    code = (
        "import os, signal, sys, threading, time\n"
        "import mpg\n"
        "threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "t0 = time.monotonic()\n"
        "try:\n"
        f"    mpg.induce({str(tictactoe / 'demos.txt')!r}, iterations=10**7, chains=2)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print(f'interrupted {time.monotonic() - t0:.3f}')\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    word, seconds = r.stdout.split()
    assert word == "interrupted"
    assert 1.0 <= float(seconds) < 30.0


def test_to_json_makes_reports_json_ready(tictactoe):
    import json
    _, report = mpg.induce(tictactoe / "demos.txt", **SMALL)
    with pytest.raises(TypeError):
        json.dumps(report)  # NumPy arrays in the trace
    ready = json.loads(json.dumps(mpg.to_json(report), allow_nan=False))
    assert ready["log_posterior"] == report["log_posterior"]
    assert ready["trace"]["log_posterior"][0] == report["trace"]["log_posterior"][0]
    assert len(ready["trace"]["chain"]) == len(report["trace"]["chain"])
    assert mpg.to_json({"x": [float("-inf"), np.float64(2.5)]}) == {"x": [None, 2.5]}


def test_the_trace_follows_the_polish_and_the_candidates_to_the_result(tictactoe):
    # Rows after the MCMC (phase polish, candidate, result) trace what raises the posterior
    # beyond the chains' best, so the trace ends at the reported grammar.
    _, report = mpg.induce(tictactoe / "demos.txt", **SMALL)
    t = report["trace"]
    phase = t["phase"]
    assert (phase == "mcmc").sum() == report["proposals"] + report["chains"]
    result = np.flatnonzero(phase == "result")
    # The last row of the chosen chain (the rows are chain-major).
    assert len(result) == 1
    assert result[0] == np.flatnonzero(t["chain"] == report["best_chain"])[-1]
    assert t["log_posterior"][result[0]] == report["log_posterior"]
    assert t["log_likelihood"][result[0]] == report["log_likelihood"]
    for c in range(report["chains"]):
        rows = np.flatnonzero(t["chain"] == c)
        mcmc = rows[phase[rows] == "mcmc"]
        after = rows[(phase[rows] == "polish") | (phase[rows] == "candidate")]
        assert (phase[rows] == "polish").sum() == 1
        assert (phase[rows] == "candidate").sum() >= 1
        # The rows continue the chain's iterations and their operator is "-".
        assert list(t["iteration"][after]) == list(range(31, 31 + len(after)))
        assert set(t["operator"][after]) == {"-"}
        # The chain's best after each step: the best accepted posterior so far, never lower.
        best = np.nanmax(t["log_posterior"][mcmc][t["accepted"][mcmc]])
        for k in after:
            if t["accepted"][k]:
                assert t["log_posterior"][k] >= best - 1e-9
                best = t["log_posterior"][k]
            assert t["current_log_posterior"][k] == pytest.approx(best, abs=1e-9)


def test_op_weights_as_a_dict_or_the_cli_string(tictactoe):
    demos = tictactoe / "demos.txt"
    only_chunk = {"merge": 0, "split": 0, "chunk": 1.0, "insert": 0}
    a = mpg.induce(demos, op_weights=only_chunk, **SMALL)
    b = mpg.induce(demos, op_weights="merge=0,split=0,chunk=1,insert=0", **SMALL)
    assert a[0].format() == b[0].format()
    ops = a[1]["trace"]["operator"]
    assert list(ops) == list(b[1]["trace"]["operator"])
    mcmc = (a[1]["trace"]["phase"] == "mcmc") & (a[1]["trace"]["iteration"] > 0)
    assert mcmc.sum() > 0 and set(ops[mcmc]) == {"chunk"}  # only chunk has a weight
    for bad, message in (({"mrege": 1}, "'mrege' is not an operator"),
                         ({"merge": "2"}, "the weight of 'merge' is '2', not a number"),
                         ({"merge": -1}, "the weight of 'merge' is '-1'"),
                         ({1: 2}, "1 is not an operator"),
                         ("merge=1,bogus=2", "'bogus' is not an operator"),
                         ("merge=2x", "the weight of 'merge' is '2x'"),
                         (3, "expected a str such as")):
        with pytest.raises(ValueError, match=re.escape(message)):
            mpg.induce(demos, op_weights=bad, **SMALL)


def test_a_misspelt_keyword_names_the_closest_parameter(tictactoe):
    demos = tictactoe / "demos.txt"
    with pytest.raises(TypeError) as caught:
        mpg.induce(demos, seeed=3)
    assert str(caught.value) == "induce(): unknown keyword argument 'seeed'; did you mean 'seed'?"
    program = mpg.compile(tictactoe / "tictactoe.mpg")
    with pytest.raises(TypeError, match=r"^Program.parse\(\): unknown keyword argument 'tree'; "
                                        r"did you mean 'trees'\?$"):
        program.parse(demos, tree=True)
    library = mpg.promp.Library.load(tictactoe / "tictactoe.promp.json")
    with pytest.raises(TypeError, match=r"^promp.ProMP.mean\(\): .*'phase'; did you mean 'phases'"):
        library["home"].mean(phase=[0.0])
    with pytest.raises(TypeError, match=r"^promp.Library.load\(\): .*'pth'; did you mean 'path'"):
        mpg.promp.Library.load(pth="x")
    with pytest.raises(TypeError, match=r"'zzz'; its arguments are source, renormalize, "
                                        r"warnings_as_errors$"):
        mpg.compile("grammar g", zzz=1)
    # Spelt right, the calls work, and a wrong type still gets pybind11's own TypeError.
    assert program.parse(demos, trees=False)["ok"]
    with pytest.raises(TypeError, match="incompatible function arguments"):
        program.sample(n="many")
