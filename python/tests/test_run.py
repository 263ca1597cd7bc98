# SPDX-License-Identifier: Apache-2.0
# Program.run / run_many against mpgc run on the tic-tac-toe example: the same run (its JSON),
# the same trajectory (its CSV), the same explanation when no sequence satisfies the targets.
import numpy as np
import pytest

import mpg
from conftest import cli


@pytest.fixture(scope="module")
def setup():
    from conftest import TICTACTOE
    lib = mpg.promp.Library.load(TICTACTOE / "tictactoe.promp.json")
    program = mpg.compile(TICTACTOE / "tictactoe.mpg")
    end = {name: lib[name].mean([1.0])[0] for name in lib.names}
    return program, lib, end


def point(v):
    return ",".join(repr(float(x)) for x in v)


def cli_run(program, end, stone, field, *extra):
    return cli("run", program.path, "--start", point(end["home"]), "--target",
               f"stone={point(stone)}", "--target", f"field={point(field)}", *extra, check=False)


def test_run_matches_cli(setup, tmp_path):
    program, lib, end = setup
    targets = {"stone": [end["pick_far"]], "field": [end["place_left"]]}
    r = program.run(lib, start=end["home"], targets=targets, seed=4)
    assert r.ok and r.sequence == ["pick_far", "close", "place_left", "open", "home"]
    csv = tmp_path / "t.csv"
    c = cli_run(program, end, end["pick_far"], end["place_left"], "--json", "--seed", 4,
                "--trajectory", csv)
    assert c.returncode == 0, c.stderr
    assert r.json == c.stdout.strip()
    text = cli_run(program, end, end["pick_far"], end["place_left"], "--tree", "--seed", 4).stdout
    assert r.tree_text in text
    dot = tmp_path / "t.dot"
    cli_run(program, end, end["pick_far"], end["place_left"], "--dot", dot, "--seed", 4)
    assert r.tree_dot == dot.read_text()
    data = np.genfromtxt(csv, delimiter=",", names=True, dtype=None, encoding="utf-8")
    tr = r.trajectory
    dofs = tr["dofs"]
    assert dofs == lib.dofs
    np.testing.assert_allclose(tr["t"], data["t"], atol=5e-7)
    assert np.array_equal(tr["segment"], data["segment"])
    assert list(tr["primitive"]) == list(data["primitive"])
    for k, d in enumerate(dofs):
        np.testing.assert_allclose(tr["q"][:, k], data[d], rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(tr["q_lo"][:, k], data[d + "_lo"], rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(tr["q_hi"][:, k], data[d + "_hi"], rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(tr["qd"][:, k], data[d + "_vel"], rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(tr["qdd"][:, k], data[d + "_acc"], rtol=1e-8, atol=1e-12)
    assert tree_symbols(r.tree)[0] == "START"


def test_points_by_primitive_name_as_on_the_command_line(setup):
    # `start="home"` is home's mean at phase 1, as `--start home` reads it: the run of the
    # numbers computed here from the library (to rounding), and byte for byte the CLI's given
    # the same names.
    program, lib, end = setup
    numbers = program.run(lib, start=end["home"], targets={"stone": [end["pick_far"]],
                                                          "field": [end["place_left"]]}, seed=4)
    c = cli("run", program.path, "--start", "home", "--target", "stone=pick_far", "--target",
            "field=place_left", "--json", "--seed", 4, check=False)
    assert c.returncode == 0, c.stderr
    for targets in ({"stone": ["pick_far"], "field": ["place_left"]},
                    {"stone": "pick_far", "field": "place_left@1"},
                    {"stone": end["pick_far"], "field": [end["place_left"]]}):
        named = program.run(lib, start="home", targets=targets, seed=4)
        assert named.sequence == numbers.sequence
        np.testing.assert_allclose(named.trajectory["q"], numbers.trajectory["q"], atol=1e-7)
        if isinstance(targets["stone"], (str, list)) and isinstance(targets["stone"][0], str):
            assert named.json == c.stdout.strip()


def test_velocities_are_the_derivative_of_the_positions(setup):
    # Central differences of the sampled positions against the reported velocities, inside
    # primitives, on one global grid; held DOFs at rest with a zero band.
    program, lib, end = setup
    targets = {"stone": [end["pick_far"]], "field": [end["place_left"]]}
    dt = 0.002
    tr = program.run(lib, start=end["home"], targets=targets, dt=dt).trajectory
    t, q, qd, seg = tr["t"], tr["q"], tr["qd"], tr["segment"]
    np.testing.assert_allclose(np.diff(t[:-1]), dt, atol=1e-12)
    inside = (seg[:-2] == seg[2:]) & (np.arange(len(t) - 2) < len(t) - 3)
    fd = (q[2:] - q[:-2]) / (2 * dt)
    assert np.abs(fd - qd[1:-1])[inside].max() < 1e-3
    held = tr["sigma"] == 0
    assert held.any() and np.all(qd[held] == 0)
    slow = program.run(lib, start=end["home"], targets=targets, dt=dt, speed=0.5).trajectory
    assert slow["duration"] == pytest.approx(2 * tr["duration"], rel=1e-12)
    with pytest.raises(ValueError):
        program.run(lib, start=end["home"], targets=targets, speed=0)


def tree_symbols(node):
    return [node["symbol"]] + [s for c in node["children"] for s in tree_symbols(c)]


def test_run_reads_the_declared_library(setup):
    program, lib, end = setup
    targets = {"stone": [end["pick_near"]], "field": [end["place_right"]]}
    a = program.run(start=end["home"], targets=targets)
    b = program.run(lib, start=end["home"], targets=targets)
    assert a.json == b.json
    assert a.sequence[0] == "pick_near" and "place_right" in a.sequence


def test_unsatisfiable_matches_cli(setup):
    program, lib, end = setup
    far = np.array([2.5, 0.3, 0, -1.5, 0, 1.8, 0.8, 0.8])
    with pytest.raises(mpg.Unsatisfiable) as e:
        program.run(lib, start=end["home"], targets={"stone": [end["pick_far"]], "field": [far]})
    c = cli_run(program, end, end["pick_far"], far)
    assert c.returncode == 3
    assert e.value.explanation in c.stderr
    assert "failed" in e.value.explanation
    assert isinstance(e.value, mpg.Error)


def test_counts_decide_before_search_in_one_line(setup):
    # Tic-tac-toe's every sequence has a terminal with keyword 'field'; no field target is given.
    program, lib, end = setup
    with pytest.raises(mpg.Unsatisfiable) as e:
        program.run(lib, start=end["home"], targets={"stone": [end["pick_near"]]})
    c = cli("run", program.path, "--start", point(end["home"]), "--target",
            f"stone={point(end['pick_near'])}", check=False)
    assert c.returncode == 3
    assert str(e.value).strip() == c.stderr.strip().removeprefix("mpgc run: ")
    assert str(e.value).strip().count("\n") == 0
    assert "no 'field' target given" in str(e.value)


def test_unknown_target_key_is_a_value_error_in_one_line(setup):
    program, lib, end = setup
    with pytest.raises(ValueError) as e:
        program.run(lib, start=end["home"], targets={"stoen": [end["pick_near"]]})
    c = cli("run", program.path, "--start", point(end["home"]), "--target",
            f"stoen={point(end['pick_near'])}", check=False)
    assert c.returncode == 2
    reason = c.stderr.strip().split("--target stoen=…: ", 1)[1]
    assert str(e.value) == "targets['stoen']: " + reason
    assert "no terminal has keyword 'stoen'" in reason


def test_run_many_matches_cli(setup):
    program, lib, end = setup
    targets = {"stone": [end["pick_far"]], "field": [end["place_left"]]}
    results = program.run_many([10, 11, 12, 13], lib, start=end["home"], targets=targets)
    c = cli_run(program, end, end["pick_far"], end["place_left"], "--json", "--seed", 10, "-n", 4)
    assert [r.json for r in results] == c.stdout.strip().splitlines()
    assert [r.seed for r in results] == [10, 11, 12, 13]


def test_run_errors_raise(setup, tmp_path):
    program, lib, end = setup
    targets = {"stone": [end["pick_far"]], "field": [end["place_left"]]}
    with pytest.raises(ValueError, match="expected 8 values"):
        program.run(lib, start=np.zeros(3), targets=targets)
    with pytest.raises(ValueError, match="no parameter"):
        program.run(lib, start=end["home"], targets=targets, params={"nope": 1})
    with pytest.raises(ValueError, match="'homee' is neither numbers nor a library primitive"):
        program.run(lib, start="homee", targets=targets)
    with pytest.raises(ValueError, match=r"targets\['stone'\]\[1\]: phase 2 outside"):
        program.run(lib, start="home", targets={"stone": ["pick_far", "pick_far@2"]})
    with pytest.raises(ValueError, match="no start state: give start="):
        program.run(lib, targets=targets)
    with pytest.raises(mpg.Error):
        program.run(tmp_path / "missing.json", start=end["home"], targets=targets)
    with pytest.raises(ValueError):
        program.run(lib, start=end["home"], targets=targets, dt=0)
    with pytest.raises(mpg.RunError):
        program.run(lib, start=end["home"], targets=targets, max_steps=3)


HOLES = """grammar holes

terminal hole1, hole2, hole3

attributes START {
  inherited holes: list<int>
}

start START(holes: list<int>) {
  START.holes = holes
}

START -> hole1 (0.34) {
           assert 1 in START.holes
         }
       | hole2 (0.33) {
           assert 2 in START.holes
         }
       | hole3 (0.33) {
           assert 3 in START.holes
         }
"""


def test_list_params_are_python_values(tmp_path):
    path = tmp_path / "holes.mpg"
    path.write_text(HOLES)
    program = mpg.compile(path)
    # Only the hole in the list given can be chosen, however the list is written.
    for holes, only in (([3], "hole3"), ((2,), "hole2"), (np.array([1]), "hole1")):
        for seed in range(5):
            assert program.run(None, params={"holes": holes}, seed=seed).sequence == [only]
    with pytest.raises(ValueError, match=r"params\['holes'\]\[1\]: not an int"):
        program.run(None, params={"holes": [1, "two"]})
    with pytest.raises(ValueError, match=r"params\['holes'\]: not a list<int>"):
        program.run(None, params={"holes": {"a": 1}})


def test_best_is_the_cli_best_and_independent_of_the_seed(setup):
    # Only the stone decides: pick_near (0.4) reaches it, pick_far (0.6) does not, and of the
    # fields TO -> RIGHT home has 0.53 against 0.47, so the most probable satisfying derivation
    # picks near and places right for every seed, as `mpgc run --best` does.
    program, lib, end = setup
    targets = {"stone": [end["pick_near"]], "field": [end["place_right"]]}
    runs = program.run_many([0, 1, 2, 3], lib, start=end["home"], targets=targets, best=True)
    assert all(r.ok for r in runs)
    assert {tuple(r.sequence) for r in runs} == {("pick_near", "close", "place_right", "open",
                                                 "home")}
    c = cli_run(program, end, end["pick_near"], end["place_right"], "--best", "--seed", 7)
    assert c.returncode == 0
    assert c.stdout.split("sequence: ")[1].split() == runs[0].sequence
    # MOVE's two productions: one runs on, the other waits, which a budget of 0 forbids.
    with pytest.raises(mpg.RunError, match="budget of 0 open partial derivations"):
        program.run(lib, start=end["home"], targets=targets, max_open=0)
