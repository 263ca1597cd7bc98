# SPDX-License-Identifier: Apache-2.0
# mpg.promp: a library learned from segments loaded with NumPy is the file mpgc promp learn
# writes; distributions checked by sampling and by the conditioning identities; connectivity as
# mpgc promp connect --json.
import json

import numpy as np
import pytest

import mpg
from conftest import cli, cli_json


def load_segments(folder):
    segments = {}
    dofs = None
    for f in sorted(folder.glob("*.csv")):
        header = f.read_text().splitlines()[0].split(",")
        dofs = header[1:]
        segments.setdefault(f.stem.rsplit("_", 1)[0], []).append(
            np.loadtxt(f, delimiter=",", skiprows=1))
    return segments, dofs


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    from conftest import TICTACTOE
    segments, dofs = load_segments(TICTACTOE / "segments")
    return mpg.promp.learn(segments, dofs, basis=8, categories=TICTACTOE / "categories.json")


def test_learn_matches_cli(learned, tictactoe, tmp_path):
    out = tmp_path / "cli.json"
    cli("promp", "learn", tictactoe / "segments", "--basis", 8, "--categories",
        tictactoe / "categories.json", "-o", out)
    mine = tmp_path / "mine.json"
    learned.save(mine)
    assert learned.path == str(mine)
    assert mine.read_text() == out.read_text()
    again = mpg.promp.Library.load(mine)
    assert again.names == learned.names and again.dofs == learned.dofs


def test_save_writes_through_a_link_like_the_cli(learned, tictactoe, tmp_path):
    out = tmp_path / "cli.json"
    cli("promp", "learn", tictactoe / "segments", "--basis", 8, "--categories",
        tictactoe / "categories.json", "-o", out)
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "lib.json"
    target.write_text("old")
    target.chmod(0o640)
    link = tmp_path / "link.json"
    link.symlink_to(target)
    learned.save(link)
    assert link.is_symlink()
    assert target.read_text() == out.read_text()
    assert target.stat().st_mode & 0o7777 == 0o640
    with pytest.raises(mpg.Error, match="is a directory"):
        learned.save(tmp_path / "real")


def test_categories_as_dicts(learned, tictactoe):
    cats = json.loads((tictactoe / "categories.json").read_text())["categories"]
    segments, dofs = load_segments(tictactoe / "segments")
    lib = mpg.promp.learn(segments, dofs, basis=8, categories=cats)
    assert lib.categories == learned.categories
    assert [c["name"] for c in lib.categories] == [c["name"] for c in cats]


def test_mean_and_cov_against_samples(learned):
    p = learned["pick_far"]
    assert p.n_dofs == len(learned.dofs) and p.basis_n == 8
    z = np.linspace(0, 1, 11)
    mean, cov = p.mean(z), p.cov(z)
    assert mean.shape == (11, p.n_dofs) and cov.shape == (11, p.n_dofs, p.n_dofs)
    draws = p.sample(4000, seed=3, phases=z)
    assert draws.shape == (4000, 11, p.n_dofs)
    sd = np.sqrt(np.einsum("kdd->kd", cov))
    # The sample mean is within 5 standard errors of the mean; the sample variance within 10 %.
    assert np.all(np.abs(draws.mean(axis=0) - mean) <= 5 * sd / np.sqrt(4000) + 1e-12)
    np.testing.assert_allclose(draws.var(axis=0), sd ** 2, rtol=0.1, atol=1e-12)
    assert np.array_equal(p.sample(2, seed=9, phases=z), p.sample(2, seed=9, phases=z))


def test_condition_passes_through_the_point(learned):
    p = learned["place_left"]
    target = p.mean([1.0])[0] + 0.01
    c = p.condition(1.0, target)
    np.testing.assert_allclose(c.mean([1.0])[0], target, atol=1e-6)
    assert np.all(np.einsum("kdd->kd", c.cov([1.0])) < np.einsum("kdd->kd", p.cov([1.0])))
    partial = p.condition(0.5, target[:1], dofs=[0], sigma=np.eye(1) * 1e-10)
    assert partial.mean([0.5])[0][0] == pytest.approx(target[0], abs=1e-6)


def test_connectivity_matches_cli(tictactoe):
    lib_path, demos = tictactoe / "tictactoe.promp.json", tictactoe / "demos.txt"
    mine = mpg.promp.Library.load(lib_path).connectivity(demos)
    theirs = cli_json("promp", "connect", lib_path, "--demos", demos)
    assert mine["primitives"] == theirs["primitives"]
    assert mine["epsilon"] == theirs["epsilon"]
    overlap = np.array([[np.nan if v is None else v for v in row] for row in theirs["overlap"]])
    np.testing.assert_array_equal(mine["overlap"], overlap)
    assert mine["con_forward"] == theirs["con_forward"]
    assert mine["categories"] == theirs["categories"]


def test_promp_errors_raise(learned, tictactoe, tmp_path):
    dofs = learned.dofs
    with pytest.raises(ValueError, match="shape"):
        mpg.promp.learn({"a": [np.zeros((5, 3))]}, dofs)
    with pytest.raises(ValueError):
        mpg.promp.learn({}, dofs)
    with pytest.raises(ValueError):
        mpg.promp.learn({"a": [np.zeros((5, len(dofs) + 1))]}, dofs, basis_kind="poly")
    with pytest.raises(mpg.Error):
        mpg.promp.learn({"a": [np.zeros((5, len(dofs) + 1))]}, dofs)  # time not increasing
    with pytest.raises(mpg.Error):
        mpg.promp.learn({"a": [np.zeros((5, len(dofs) + 1))]}, dofs, categories=[{"name": "x"}])
    with pytest.raises(mpg.Error, match="cannot open|No such"):
        mpg.promp.Library.load(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(mpg.Error):
        mpg.promp.Library.load(bad)
    with pytest.raises(KeyError):
        learned["nope"]
    with pytest.raises(ValueError):
        learned["home"].mean([1.5])
    with pytest.raises(ValueError):
        learned["home"].mean([[0.1]])
    with pytest.raises(mpg.Error):
        learned["home"].condition(0.5, np.zeros(3))
    with pytest.raises(ValueError):
        learned["home"].sample(0)
    with pytest.raises(mpg.Error):
        learned.connectivity(["home nope"])
    with pytest.raises(mpg.Error):
        learned.save(tmp_path / "no" / "such" / "dir.json")
    with pytest.raises(ValueError):
        learned.save(tmp_path / "x.json", digits=3)
