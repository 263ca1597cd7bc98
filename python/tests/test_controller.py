# SPDX-License-Identifier: Apache-2.0
# Program.run's controller plan and re-planning against mpgc run on tic-tac-toe: the same
# JointTrajectory JSON (rate, joints, limits, fit_limits, joint_trajectory), the same limit
# violation, the same re-plan from a moving state (start_velocity, current, done), the same
# usage errors; and the re-plan joins the state in position and velocity.
import json

import numpy as np
import pytest

import mpg
from conftest import ROOT, cli

JOINTS = ROOT / "examples" / "panda.joints"
LIMITS = ROOT / "examples" / "panda.limits"


@pytest.fixture(scope="module")
def setup():
    from conftest import TICTACTOE
    lib = mpg.promp.Library.load(TICTACTOE / "tictactoe.promp.json")
    program = mpg.compile(TICTACTOE / "tictactoe.mpg")
    end = {name: lib[name].mean([1.0])[0] for name in lib.names}
    targets = {"stone": [end["pick_far"]], "field": [end["place_left"]]}
    return program, lib, end, targets


def point(v):
    return ",".join(repr(float(x)) for x in v)


def cli_run(program, end, *extra):
    return cli("run", program.path, "--start", point(end["home"]), "--target",
               f"stone={point(end['pick_far'])}", "--target",
               f"field={point(end['place_left'])}", *extra, check=False)


def test_joint_trajectory_is_the_cli_one(setup, tmp_path):
    program, lib, end, targets = setup
    r = program.run(lib, start=end["home"], targets=targets, rate=500, joints=str(JOINTS),
                    limits=str(LIMITS), joint_trajectory=True)
    out = tmp_path / "jt.json"
    c = cli_run(program, end, "--rate", 500, "--joints", JOINTS, "--limits", LIMITS,
                "--joint-trajectory", out)
    assert c.returncode == 0, c.stderr
    assert r.joint_trajectory == out.read_text()
    assert r.speed_factor == 1.0
    jt = json.loads(r.joint_trajectory)
    assert jt["joint_names"][0] == "panda_joint1" and "hand" not in jt["joint_names"]
    # The trajectory is on the same 500 Hz grid, its arm columns the JSON's points.
    tr = r.trajectory
    np.testing.assert_allclose(np.diff(tr["t"][:-1]), 0.002, atol=1e-12)
    assert len(jt["points"]) == len(tr["t"])
    k = tr["dofs"].index("arm_2")
    np.testing.assert_allclose([p["velocities"][1] for p in jt["points"]], tr["qd"][:, k],
                               rtol=1e-12, atol=1e-15)
    assert program.run(lib, start=end["home"], targets=targets).joint_trajectory is None


def test_limits_and_fit_limits_are_the_cli_ones(setup, tmp_path):
    program, lib, end, targets = setup
    with pytest.raises(mpg.RunError) as e:
        program.run(lib, start=end["home"], targets=targets, limits=str(LIMITS), speed=3)
    c = cli_run(program, end, "--limits", LIMITS, "--speed", 3)
    assert c.returncode == 1
    assert str(e.value) == c.stderr.strip().removeprefix("mpgc run: error: ")
    assert "exceeds its acceleration limit" in str(e.value)
    r = program.run(lib, start=end["home"], targets=targets, limits=str(LIMITS), speed=3,
                    fit_limits=True, joint_trajectory=True)
    out = tmp_path / "fit.json"
    c = cli_run(program, end, "--limits", LIMITS, "--speed", 3, "--fit-limits",
                "--joint-trajectory", out)
    assert c.returncode == 0, c.stderr
    assert f"speed factor: {r.speed_factor:.4f}" in c.stdout
    assert r.speed_factor < 1
    assert r.joint_trajectory == out.read_text()
    # The slowed plan is what the trajectory samples: its duration is the fast one's / factor.
    fast = program.run(lib, start=end["home"], targets=targets, speed=3).trajectory["duration"]
    assert r.trajectory["duration"] == pytest.approx(fast / r.speed_factor, rel=1e-12)
    with pytest.raises(ValueError):
        program.run(lib, start=end["home"], targets=targets, rate=0)


def mid_run_state(setup, index):
    """The state of the 500 Hz plan at point `index` (in pick_far) and its phase there."""
    program, lib, end, targets = setup
    r = program.run(lib, start=end["home"], targets=targets, rate=500)
    tr = r.trajectory
    T = tr["segment_start"][1]
    assert tr["segment"][index] == 0
    return tr["q"][index], tr["qd"][index], tr["t"][index] / T


def test_replan_is_the_cli_one_and_joins_the_state(setup):
    program, lib, end, targets = setup
    q, v, z0 = mid_run_state(setup, 300)
    r = program.run(lib, start=q, targets=targets, start_velocity=v,
                    current=f"pick_far@{z0!r}", dt=0.002)
    c = cli("run", program.path, "--start", point(q), "--start-velocity", point(v),
            "--current", f"pick_far@{z0!r}", "--target", f"stone={point(end['pick_far'])}",
            "--target", f"field={point(end['place_left'])}", "--json")
    assert r.json == c.stdout.strip()
    assert r.sequence == ["pick_far", "close", "place_left", "open", "home"]
    tr = r.trajectory
    assert np.abs(tr["q"][0] - q).max() < 1e-3
    # The velocity at the join by a one-sided second-order difference of the positions.
    fd = (-3 * tr["q"][0] + 4 * tr["q"][1] - tr["q"][2]) / (2 * 0.002)
    assert np.abs(fd - v).max() < 1e-3 + 2 * 0.002 * np.abs(tr["qdd"][:3]).max()
    assert np.abs(tr["qd"][0] - v).max() < 1e-6


def test_replan_after_executed_primitives(setup):
    # In place_left, after pick_far and close: only the field target is left.
    program, lib, end, targets = setup
    full = program.run(lib, start=end["home"], targets=targets, rate=500).trajectory
    i = int(np.searchsorted(full["t"], full["segment_start"][2] + 0.5))
    T = full["segment_start"][3] - full["segment_start"][2]
    z0 = (full["t"][i] - full["segment_start"][2]) / T
    r = program.run(lib, start=full["q"][i], targets={"field": [end["place_left"]]},
                    start_velocity=full["qd"][i], current=f"place_left@{z0!r}",
                    done=["pick_far", "close"], rate=500)
    assert r.sequence == ["place_left", "open", "home"]
    assert np.abs(r.trajectory["qd"][0] - full["qd"][i]).max() < 1e-6
    many = program.run_many([0, 1], lib, start=full["q"][i],
                            targets={"field": [end["place_left"]]},
                            start_velocity=full["qd"][i], current=f"place_left@{z0!r}",
                            done=["pick_far", "close"])
    assert [m.sequence for m in many] == [r.sequence, r.sequence]


def test_replan_errors_are_the_cli_ones(setup):
    program, lib, end, targets = setup
    for kwargs, flags in [({"current": "pick_fa@0.1"}, ["--current", "pick_fa@0.1"]),
                          ({"current": "pick_far@1.5"}, ["--current", "pick_far@1.5"]),
                          ({"start_velocity": [0.1, 0.2]}, ["--start-velocity", "0.1,0.2"]),
                          ({"done": ["close"]}, ["--done", "close"])]:
        with pytest.raises(ValueError) as e:
            program.run(lib, start=end["home"], targets=targets, **kwargs)
        c = cli_run(program, end, *flags)
        assert c.returncode == 2
        assert str(e.value) == c.stderr.strip().removeprefix("mpgc run: error: ")
    # A state that the current primitive cannot reach at its phase is unsatisfiable, and says so.
    with pytest.raises(mpg.Unsatisfiable) as e:
        program.run(lib, start=end["home"], targets=targets, current="pick_far@0.5")
    assert "the robot's position is" in e.value.explanation
    assert "from pick_far at phase 0.50" in e.value.explanation
