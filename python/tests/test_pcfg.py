# SPDX-License-Identifier: Apache-2.0
# Program.parse / sample / fit / score: closed forms on tiny grammars, and the same numbers as
# mpgc parse / sample / fit / score on the bundled tic-tac-toe example.
import math

import pytest

import mpg
from conftest import cli, cli_json

# S -> a S (0.3) | b (0.7): p(a^k b) = 0.3^k 0.7, one parse each.
CHAIN = "grammar chain\nterminal a, b\nstart S\nS -> a S (0.3)\n  | b (0.7)\n"


def test_parse_closed_form():
    p = mpg.compile(CHAIN)
    r = p.parse([["a", "a", "b"], "b", "a b"], trees=True)
    expected = [2 * math.log(0.3) + math.log(0.7), math.log(0.7), math.log(0.3) + math.log(0.7)]
    got = [s["log_likelihood"] for s in r["sequences"]]
    assert got == pytest.approx(expected, rel=1e-12)
    assert r["log_likelihood"] == pytest.approx(sum(expected), rel=1e-12)
    assert [s["parses"] for s in r["sequences"]] == [1, 1, 1]
    assert r["demonstrations"] == 3 and r["distinct"] == 3
    tree = r["sequences"][2]["tree"]
    assert tree["symbol"] == "S" and tree["probability"] == pytest.approx(0.3)
    assert [c["symbol"] for c in tree["children"]] == ["a", "S"]


def test_parse_outside_the_language():
    r = mpg.compile(CHAIN).parse(["a a", "b a"])
    assert not r["ok"]
    assert [s["ok"] for s in r["sequences"]] == [False, False]
    assert [s["fail_position"] for s in r["sequences"]] == [2, 1]
    assert r["log_likelihood"] == -math.inf


def test_parse_matches_cli(tictactoe):
    g, demos = tictactoe / "tictactoe.mpg", tictactoe / "demos.txt"
    mine = mpg.compile(g).parse(demos, trees=True)
    theirs = cli_json("parse", g, "--demos", demos, "--tree")
    assert mine["log_likelihood"] == theirs["log_likelihood"]
    assert mine["distinct"] == theirs["distinct"]
    for a, b in zip(mine["sequences"], theirs["sequences"], strict=True):
        assert a["terminals"] == b["terminals"]
        assert a["log_likelihood"] == b["log_likelihood"]
        assert a["viterbi_log_likelihood"] == b["viterbi_log_likelihood"]
        assert a["parses"] == b["parses"]
        assert a["tree"] == b["tree"]


def test_read_demonstrations(tictactoe):
    seqs = mpg.read_demonstrations(tictactoe / "demos.txt")
    lines = [l.split() for l in (tictactoe / "demos.txt").read_text().splitlines()
             if l.strip() and not l.lstrip().startswith("#")]
    assert seqs == lines


def test_sample_matches_cli(tictactoe):
    g = tictactoe / "tictactoe.mpg"
    mine = mpg.compile(g).sample(25, seed=7)
    theirs = cli_json("sample", g, "-n", 25, "--seed", 7)
    assert mine == [s["terminals"] for s in theirs["sequences"]]
    assert mine != mpg.compile(g).sample(25, seed=8)


def test_fit_closed_form():
    # S -> a (p) | b (1 - p) on a, a, b: the maximum-likelihood p is 2/3, written with 15
    # digits or, by default, 4 (0.6667 and 0.3333, summing to 1).
    two = mpg.compile("grammar two\nterminal a, b\nstart S\nS -> a (0.5)\n  | b (0.5)\n")
    r = two.fit(["a", "a", "b"], digits=15).parse(["a", "b"])
    assert [s["log_likelihood"] for s in r["sequences"]] == pytest.approx(
        [math.log(2 / 3), math.log(1 / 3)], rel=1e-9)
    r = two.fit(["a", "a", "b"]).parse(["a", "b"])
    assert [s["log_likelihood"] for s in r["sequences"]] == pytest.approx(
        [math.log(0.6667), math.log(0.3333)], rel=1e-12)
    with pytest.raises(ValueError, match="digits must be in 1..15"):
        two.fit(["a"], digits=0)


def test_fit_matches_cli(tictactoe, tmp_path):
    g, demos = tictactoe / "tictactoe.mpg", tictactoe / "demos.txt"
    out = tmp_path / "fitted.mpg"
    cli("fit", g, "--demos", demos, "-o", out)
    assert mpg.compile(g).fit(demos).format() == out.read_text()


@pytest.mark.parametrize("prior", ["geometric-poisson", "grammar-poisson", "mdl"])
@pytest.mark.parametrize("fit", [False, True])
def test_score_matches_cli(tictactoe, prior, fit):
    g, demos = tictactoe / "table2.mpg", tictactoe / "demos.txt"
    mine = mpg.compile(g).score(demos, prior=prior, fit=fit)
    args = ["score", g, "--demos", demos, "--prior", prior] + (["--fit"] if fit else [])
    theirs = cli_json(*args)
    for key in ("log_likelihood", "log_prior", "log_posterior", "generates_all"):
        assert mine[key] == theirs[key], key
    assert mine["log_priors"] == theirs["log_priors"]


def test_parse_allow_unknown_fails_only_that_demonstration():
    p = mpg.compile(CHAIN)
    with pytest.raises(mpg.CompileError):
        p.parse(["a b", "a zz b", "b"])
    r = p.parse(["a b", "a zz b", "b"], allow_unknown=True)
    ok = [s["ok"] for s in r["sequences"]]
    assert ok == [True, False, True]
    bad = r["sequences"][1]
    assert bad["terminals"] == ["a", "zz", "b"]
    assert bad["fail_position"] == 1 and bad["log_likelihood"] == -math.inf
    # The others keep their closed forms: P(a b) = 0.3 * 0.7, P(b) = 0.7.
    assert r["sequences"][0]["log_likelihood"] == pytest.approx(math.log(0.21), rel=1e-12)
    assert r["sequences"][2]["log_likelihood"] == pytest.approx(math.log(0.7), rel=1e-12)
    assert r["log_likelihood"] == -math.inf and not r["ok"]


def test_pcfg_errors_raise(tictactoe):
    p = mpg.compile(CHAIN)
    with pytest.raises(mpg.CompileError) as e:
        p.parse(["a b", "a c"])
    assert e.value.diagnostics[0][:3] == ("<demonstrations>", 2, 3)  # "a c": c at column 3
    with pytest.raises(mpg.CompileError):
        p.parse(["S"])  # a non-terminal is not a terminal
    with pytest.raises(ValueError):
        p.parse([["a", 3]])
    with pytest.raises(ValueError):
        p.parse([["a b"]])
    with pytest.raises(ValueError):
        p.parse(42)
    with pytest.raises(mpg.Error, match="cannot open"):
        p.parse(str(tictactoe / "missing.txt"))
    # A missing file is both an mpg.Error and Python's FileNotFoundError.
    for missing in (lambda: p.parse(tictactoe / "missing.txt"),
                    lambda: mpg.compile(tictactoe / "missing.mpg"),
                    lambda: mpg.promp.Library.load(tictactoe / "missing.json")):
        with pytest.raises(FileNotFoundError) as e:
            missing()
        assert isinstance(e.value, mpg.Error) and isinstance(e.value, mpg.FileNotFoundError)
    # A string is a path; one that reads like terminals says how to pass text.
    with pytest.raises(ValueError, match=r"read as a path.*pass a list of them: \['a b'\]"):
        p.parse("a b")
    # Every item of a list is a demonstration: its index and what it should be.
    with pytest.raises(ValueError, match="demonstration 1: expected a str of space-separated "
                                         "terminals or a list of str, got int"):
        p.parse(["a b", 3])
    # An empty demonstration is refused with its index, so results stay one per input.
    with pytest.raises(ValueError, match="demonstration 1 is empty"):
        p.parse(["a b", "", "b"])
    with pytest.raises(mpg.Error):
        p.fit(["a a"])  # not in the language
    with pytest.raises(ValueError):
        p.fit(["b"], max_iterations=0)
    with pytest.raises(ValueError, match="unknown prior"):
        p.score(["b"], prior="nope")
    with pytest.raises(mpg.Error):
        mpg.compile("grammar d\nterminal a\nstart S\nS -> S (0.5)\n  | S S (0.5)\n").sample(1)
