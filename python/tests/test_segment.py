# SPDX-License-Identifier: Apache-2.0
# mpg.segment: the same library call as mpgc segment, so the same folder byte for byte; arrays
# and paths give the same segmentation; bad recordings raise mpg.Error with the position.
import numpy as np
import pytest

import mpg
from conftest import cli, ROOT

RECORDINGS = sorted((ROOT / "examples" / "tictactoe" / "recordings").glob("turn_*.csv"))


def test_segment_matches_cli(tmp_path):
    cli("segment", *RECORDINGS, "-o", tmp_path / "cli", "--seed", 2)
    result = mpg.segment(RECORDINGS, output=tmp_path / "py", seed=2)
    for f in sorted((tmp_path / "cli").rglob("*")):
        if f.is_file():
            mine = tmp_path / "py" / f.relative_to(tmp_path / "cli")
            assert mine.read_bytes() == f.read_bytes(), f.name
    demos = (tmp_path / "cli" / "demos.txt").read_text().splitlines()
    assert [" ".join(d) for d in result["demos"]] == demos
    assert result["K"] == len(result["library"])
    assert len(result["recordings"]) == len(RECORDINGS)
    first = result["recordings"][0]
    assert first["boundaries"][0] == 0
    assert len(first["labels"]) == len(first["boundaries"]) - 1 == len(first["log_likelihood"])


def test_arrays_give_the_same_segmentation():
    header = RECORDINGS[0].read_text().splitlines()[0].split(",")
    arrays = [np.loadtxt(f, delimiter=",", skiprows=1) for f in RECORDINGS]
    a = mpg.segment(arrays, dofs=header[1:])
    b = mpg.segment(RECORDINGS)
    assert a["demos"] == b["demos"]
    assert [r["boundaries"] for r in a["recordings"]] == [r["boundaries"] for r in b["recordings"]]


def test_bad_recordings_raise(tmp_path):
    bad = tmp_path / "ragged.csv"
    lines = RECORDINGS[0].read_text().splitlines()[:5] + ["0.3,1,2"]
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(mpg.Error, match="ragged.csv:6:8: ragged row"):
        mpg.segment([*RECORDINGS, bad], output=tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(ValueError, match="dofs"):
        mpg.segment([np.zeros((10, 3))])
