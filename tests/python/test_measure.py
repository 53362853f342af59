"""footfall.measure(): the statistics of a retargeting, equal to the CLI's."""

import json

import pytest

import footfall
from conftest import WALK, cli


@pytest.mark.parametrize("target, method", [("paper-table1", "limb-vector"), ("uniform-80", "root-scale")])
def test_measure_equals_the_cli_stats(walk, tmp_path, target, method):
    stats = tmp_path / "stats.json"
    cli("retarget", WALK, "--target", target, "--method", method, "-o", tmp_path / "out.bvh", "--stats", stats)
    expected = json.loads(stats.read_text())
    result = footfall.retarget(walk, target, method=method)
    measured = footfall.measure(result, walk)
    # One record, one schema: the whole dict is the CLI's stats.json.
    assert measured == expected
    assert measured["ground_match"] == ("robust" if method == "limb-vector" else None)


def test_measure_defaults_to_the_result_source_and_repeats(walk):
    result = footfall.retarget(walk, "paper-table1")
    first = footfall.measure(result)
    assert footfall.measure(result, walk) == first
    assert first["invariants"]["max_direction_error_deg"] < 0.1
    assert first["invariants"]["max_length_ratio_error"] < 1e-4
    assert first["retarget"]["frames"] == walk.num_frames


def test_measuring_against_another_clip_raises(walk, clips):
    other = next(c for c in clips.values() if c.num_frames != walk.num_frames)
    result = footfall.retarget(walk, "uniform-80")
    with pytest.raises(footfall.Error) as caught:
        footfall.measure(result, other)
    assert "not retargeted from this source" in str(caught.value)
