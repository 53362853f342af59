"""footfall.sample_targets(): seeded bodies in the target-spec language."""

import numpy as np
import pytest

import footfall


def factors(spec):
    return {k: float(v) for k, v in (item.split("=") for item in spec.split(","))}


def test_the_same_seed_gives_the_same_bodies():
    a = footfall.sample_targets(6, 2012)
    assert a == footfall.sample_targets(6, 2012)
    assert a != footfall.sample_targets(6, 2013)
    assert len(set(a)) == 6
    # Body i depends only on (seed, i), not on the count.
    assert footfall.sample_targets(3, 2012) == a[:3]


def test_ranges_bound_the_bodies():
    for spec in footfall.sample_targets(40, 7, uniform_min=0.9, uniform_max=1.0, segment_sigma=0.02):
        f = factors(spec)
        assert 0.9 <= f["uniform"] <= 1.0
        assert 0.9 * 0.8 <= f["thigh"] <= 1.0 * 1.2


def test_asymmetric_bodies_name_the_right_side():
    assert any(".right=" in s for s in footfall.sample_targets(4, 1, symmetric=False))
    assert not any(".right=" in s for s in footfall.sample_targets(4, 1))


def test_each_body_is_a_target(walk):
    spec = footfall.sample_targets(1, 99)[0]
    result = footfall.retarget(walk, spec)
    assert np.isfinite(result.positions).all() and result.target == spec


@pytest.mark.parametrize(
    "count, ranges, message",
    [
        (0, {}, "count"),
        (2, {"uniform_min": 1.3, "uniform_max": 1.2}, "uniform_max"),
        (2, {"segment_sigma": 2.0}, "segment_sigma"),
        (2, {"symmetric": 1}, "symmetric"),
        (2, {"segment_min": "0.5"}, "segment_min"),
    ],
)
def test_bad_specs_raise(count, ranges, message):
    with pytest.raises(footfall.Error) as caught:
        footfall.sample_targets(count, 1, **ranges)
    assert message in str(caught.value)


def test_an_unknown_range_is_a_type_error():
    with pytest.raises(TypeError, match="sigma"):
        footfall.sample_targets(2, 1, sigma=0.1)
