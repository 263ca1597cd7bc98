# SPDX-License-Identifier: Apache-2.0
# mpg.compile and the printers against mpgc fmt / compile / check on the bundled examples.
from pathlib import Path

import pytest

import mpg
from conftest import ROOT, cli

EXAMPLES = sorted((ROOT / "examples").glob("*/*.mpg"))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_printers_match_cli(path):
    p = mpg.compile(path)
    assert p.path == str(path)
    assert p.format() == cli("fmt", path).stdout
    assert p.to_json() == cli("compile", path, "--emit", "json").stdout
    assert p.to_dot() == cli("compile", path, "--emit", "dot").stdout
    assert p.expand() == cli("compile", path, "--expand", "--emit", "mpg").stdout


def test_text_and_file_compile_alike(tictactoe):
    path = tictactoe / "tictactoe.mpg"
    from_text = mpg.compile(path.read_text())
    from_file = mpg.compile(str(path))
    assert from_text.format() == from_file.format()
    assert from_text.name == "tictactoe"
    assert from_text.library == "tictactoe.promp.json"
    assert set(from_text.terminals) == {"pick_near", "pick_far", "place_left", "place_right",
                                        "close", "open", "home"}
    assert "START" in from_text.nonterminals


def test_compile_error_positions_match_mpgc_check(tmp_path):
    bad = tmp_path / "bad.mpg"
    bad.write_text("grammar bad\nterminal a, b\nstart S\nS -> a T (1.0)\nS -> b (0.5)\n")
    with pytest.raises(mpg.CompileError) as e:
        mpg.compile(bad)
    diags = e.value.diagnostics
    errors = [d for d in diags if d[3] == "error"]
    assert errors, diags
    stderr = cli("check", bad, check=False).stderr
    for file, line, col, _severity, message in errors:
        assert f"{file}:{line}:{col}: error: {message}" in stderr
    assert str(e.value).startswith(str(bad))
    assert isinstance(e.value, mpg.Error)


def test_errors_raise(tmp_path):
    with pytest.raises(mpg.Error, match="cannot open"):
        mpg.compile(Path(tmp_path / "missing.mpg"))
    with pytest.raises(mpg.CompileError):
        mpg.compile("grammar g\nstart S\nS -> (1.0)\n")
    with pytest.raises(mpg.Error, match="is a directory"):
        mpg.compile(Path(tmp_path))
    with pytest.raises(TypeError):
        mpg.compile(42)


def test_warnings_as_errors():
    text = "grammar w\nterminal a, b\nstart S\nS -> a (1.0)\nU -> b (1.0)\n"
    p = mpg.compile(text)
    assert any(d[3] == "warning" for d in p.warnings)
    with pytest.raises(mpg.CompileError):
        mpg.compile(text, warnings_as_errors=True)


def test_renormalize():
    text = "grammar r\nterminal a, b\nstart S\nS -> a (0.2)\n  | b (0.2)\n"
    with pytest.raises(mpg.CompileError):
        mpg.compile(text)
    p = mpg.compile(text, renormalize=True)
    assert "(0.5)" in p.format()


def test_version_matches_mpgc():
    assert cli("--version").stdout.strip() == f"mpgc {mpg.__version__}"
    assert mpg.__version__.count(".") == 2


def _induce_small(path):
    program, _ = mpg.induce(path, iterations=20, chains=1, seed=3)
    return program


def test_programs_and_libraries_pickle(tictactoe):
    import concurrent.futures
    import copy
    import multiprocessing
    import pickle
    lib = mpg.promp.Library.load(tictactoe / "tictactoe.promp.json")
    program = mpg.compile(tictactoe / "tictactoe.mpg")
    again = pickle.loads(pickle.dumps(program))
    assert again.format() == program.format() and again.path == program.path
    demos = tictactoe / "demos.txt"
    assert again.parse(demos)["log_likelihood"] == program.parse(demos)["log_likelihood"]
    lib2 = pickle.loads(pickle.dumps(lib))
    assert lib2.names == lib.names and lib2.path == lib.path
    for name in lib.names:  # 17 digits: every number reads back exactly
        assert (lib2[name].mean([0.0, 0.5, 1.0]) == lib[name].mean([0.0, 0.5, 1.0])).all()
    start = lib["home"].mean([1.0])[0]
    targets = {"stone": "pick_far", "field": "place_left"}
    assert (again.run(lib2, start=start, targets=targets).json ==
            program.run(lib, start=start, targets=targets).json)
    assert copy.copy(program) is program and copy.deepcopy(program) is program
    # A worker process can return a Program (it travels as a pickle).
    with concurrent.futures.ProcessPoolExecutor(
            1, mp_context=multiprocessing.get_context("spawn")) as pool:
        induced = pool.submit(_induce_small, str(demos)).result(timeout=120)
    assert induced.format() == _induce_small(str(demos)).format()


def test_a_str_that_looks_like_a_missing_path_says_so(tmp_path):
    with pytest.raises(mpg.FileNotFoundError, match="no such file.*as a path when it names"):
        mpg.compile(str(tmp_path / "typo.mpg"))
    with pytest.raises(FileNotFoundError):
        mpg.compile("examples/nope/missing.mpg")
