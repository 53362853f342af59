"""footfall.retarget(): targets in the one spec language, the methods' invariants, the
CLI's output, errors, and the GIL released while it works."""

import threading
import time

import numpy as np
import pytest

import footfall
from conftest import CLIPS, DATA, WALK, cli


@pytest.mark.parametrize("path", CLIPS, ids=lambda p: p.name)
def test_root_scale_to_uniform_60_scales_every_joint_about_the_ground(clips, path):
    # docs/method.md, "Checks": uniform-60 with RootScale puts every joint at 0.6 x its source
    # position about the ground (y = 0, horizontally about the origin).
    clip = clips[path]
    result = footfall.retarget(clip, "uniform-60", method="root-scale")
    assert result.scale == pytest.approx(0.6, abs=1e-12)
    assert np.max(np.abs(result.positions - 0.6 * clip.positions)) < 1e-9
    assert result.ground_delta_m == 0.0 and result.unreachable_frames == 0


def test_identity_copy_returns_the_source(walk):
    result = footfall.retarget(walk, "identity", method="copy")
    np.testing.assert_allclose(result.positions, walk.positions, atol=1e-12)
    np.testing.assert_array_equal(result.rotations, walk.rotations)


def test_limb_vector_keeps_the_feet_on_their_source_directions(walk):
    result = footfall.retarget(walk, "paper-table1")
    legs = walk.legs
    for side in ("left", "right"):
        hip, ankle = legs[side]["hip"], legs[side]["ankle"]
        source = walk.positions[:, ankle] - walk.positions[:, hip]
        target = result.positions[:, ankle] - result.positions[:, hip]
        cos = np.sum(source * target, -1) / np.linalg.norm(source, axis=-1) / np.linalg.norm(target, axis=-1)
        reached = result.reachable[:, 0 if side == "left" else 1]
        assert np.degrees(np.arccos(np.clip(cos[reached], -1, 1))).max() < 0.1
        np.testing.assert_allclose(
            np.linalg.norm(target, axis=-1)[reached] / np.linalg.norm(source, axis=-1)[reached], result.scale, atol=1e-4
        )


def test_a_segments_dict_is_the_same_body_as_its_spec_string(walk):
    spec = footfall.retarget(walk, "thigh=0.5,shin=0.341m,uniform=0.6")
    forms = [
        {"thigh": 0.5, "shin": "0.341m", "uniform": 0.6},
        {"thigh": "0.5", "shin": {"length_m": 0.341}, "uniform": {"factor": 0.6}},
    ]
    for form in forms:
        d = footfall.retarget(walk, form)
        for name in ("rotations", "translations", "positions", "offsets"):
            assert np.array_equal(getattr(d, name), getattr(spec, name)), (form, name)
        assert d.scale == spec.scale and d.ground_delta_m == spec.ground_delta_m
        assert d.target == "thigh=0.5,shin=0.341m,uniform=0.6"
    other = footfall.retarget(walk, {"thigh": 0.5, "shin": "0.341m", "uniform": 0.61})
    assert not np.array_equal(other.offsets, spec.offsets)
    # An empty mapping, as a config's `segments: {}`, is the source's own body.
    empty = footfall.retarget(walk, {})
    assert empty.target == "uniform=1"
    assert np.array_equal(empty.positions, footfall.retarget(walk, "identity").positions)


def test_presets_are_their_specs(walk):
    assert set(footfall.PRESETS) >= {"identity", "paper-table1", "uniform-60"}
    for name in ("paper-table1", "child"):
        by_name = footfall.retarget(walk, name)
        by_spec = footfall.retarget(walk, footfall.PRESETS[name])
        assert np.array_equal(by_name.positions, by_spec.positions)


def test_the_result_equals_the_cli_output_read_back(walk, tmp_path):
    out = tmp_path / "table1.bvh"
    cli("retarget", WALK, "--target", "paper-table1", "--method", "limb-vector", "-o", out)
    written = footfall.read(out, unit_m=1, up="y", trim=0)
    result = footfall.retarget(walk, "paper-table1", method="limb-vector")
    assert written.num_frames == result.num_frames
    np.testing.assert_allclose(written.positions, result.positions, atol=1e-9)


def test_a_skeleton_file_target(walk):
    other = DATA / "cmu-bvh" / "07_12.bvh"
    as_str = footfall.retarget(walk, str(other))
    as_path = footfall.retarget(walk, other)
    assert np.array_equal(as_str.positions, as_path.positions)
    assert as_str.target == str(other)
    # Thigh and shin are one bone each: the file's lengths exactly (multi-bone segments get
    # the file's total length, spread by one factor).
    file_offsets = footfall.read(other).offsets
    for leg in walk.legs.values():
        bones = [leg["knee"], leg["ankle"]]
        np.testing.assert_allclose(np.linalg.norm(as_str.offsets[bones], axis=1),
                                   np.linalg.norm(file_offsets[bones], axis=1), atol=1e-12)


def test_contact_lock_is_selected_by_its_name_and_moves_only_feet_in_the_ground_plane(walk):
    limb = footfall.retarget(walk, "paper-table1")
    lock = footfall.retarget(walk, "paper-table1", method="contact-lock")
    assert lock.method == "contact-lock"
    # The root is limb-vector's; heights of the feet too; the feet move in x and z.
    np.testing.assert_array_equal(lock.translations[:, 0], limb.translations[:, 0])
    legs = walk.legs
    feet = [legs[side][point] for side in ("left", "right") for point in ("ankle", "toe")]
    np.testing.assert_allclose(lock.positions[:, feet, 1], limb.positions[:, feet, 1], atol=1e-9)
    assert np.abs(lock.positions[:, feet] - limb.positions[:, feet]).max() > 1e-4


def test_names_come_from_core():
    assert footfall.METHODS == ("copy", "root-scale", "limb-vector", "contact-lock")
    assert footfall.GROUND_MATCHES == ("paper", "robust")
    assert "thigh" in footfall.SEGMENTS and "uniform" in footfall.SEGMENTS


@pytest.mark.parametrize(
    "target, kwargs, message",
    [
        ("tail=2", {}, "target: unknown segment 'tail'"),
        ("giant", {}, "unknown target 'giant'"),
        ({"tail": 2}, {}, "target: unknown segment 'tail'"),
        ({"thigh": 11}, {}, "target['thigh']:"),
        ({"thigh": "0.2x"}, {}, "target['thigh']:"),
        ({"thigh": {"factor": 1, "length_m": 1}}, {}, "target['thigh']: expected a factor"),
        ("uniform-60", {"method": "ik"}, "method: expected one of copy, root-scale, limb-vector, contact-lock, got 'ik'"),
        ("uniform-60", {"ground_match": "min"}, "ground_match: expected one of paper, robust"),
        ("uniform-60", {"ground_height_m": float("nan")}, ""),
        ("no/such/target.bvh", {}, "no/such/target.bvh"),
    ],
)
def test_bad_targets_and_options_raise(walk, target, kwargs, message):
    with pytest.raises(footfall.Error) as caught:
        footfall.retarget(walk, target, **kwargs)
    assert message in str(caught.value)


def test_a_target_of_another_type_is_a_type_error(walk):
    with pytest.raises(TypeError):
        footfall.retarget(walk, 0.6)


def test_the_gil_is_released_while_reading_and_retargeting(tmp_path):
    # A long clip (the 3dsMax conversion's motion ten times over), so a call takes long
    # enough to see. A spinning Python thread notes the longest time it went without
    # running: a call holding the GIL would stop it for the whole call.
    source = DATA / "cmu-bvh-alt" / "131_01_max.bvh"
    header, motion = source.read_text().split("MOTION\n")
    lines = motion.splitlines()
    frames = lines[2:]
    long_clip = tmp_path / "long.bvh"
    long_clip.write_text(
        header + "MOTION\n" + f"Frames: {10 * len(frames)}\n" + lines[1] + "\n" + "\n".join(frames * 10) + "\n"
    )

    def longest_pause(call):
        stop = threading.Event()
        pause = [0.0]

        def spin():
            last = time.perf_counter()
            while not stop.is_set():
                now = time.perf_counter()
                pause[0] = max(pause[0], now - last)
                last = now

        spinner = threading.Thread(target=spin)
        spinner.start()
        time.sleep(0.02)
        start = time.perf_counter()
        value = call()
        duration = time.perf_counter() - start
        stop.set()
        spinner.join()
        return value, duration, pause[0]

    clip, read_s, read_pause = longest_pause(lambda: footfall.read(long_clip))
    _, retarget_s, retarget_pause = longest_pause(lambda: footfall.retarget(clip, "paper-table1"))
    for duration, pause in ((read_s, read_pause), (retarget_s, retarget_pause)):
        assert duration > 0.05, "the call is too short to tell"
        assert pause < duration / 2, (duration, pause)
