"""footfall.read(): clips as numpy arrays, checked against the CLI and against an
independent BVH parser and forward kinematics written here in numpy."""

import re

import numpy as np
import pytest

import footfall
from conftest import CLIPS, FIXTURES, WALK, cli


def test_arrays_have_the_shapes_inspect_reports(clips, inspected):
    for path, clip in clips.items():
        info = inspected[path]
        frames, joints = info["frames"], len(info["joints"])
        assert (clip.num_frames, clip.num_joints) == (frames, joints), path
        assert clip.rotations.shape == (frames, joints, 4)
        assert clip.translations.shape == (frames, joints, 3)
        assert clip.positions.shape == (frames, joints, 3)
        for name in ("rotations", "translations", "positions"):
            assert np.isfinite(getattr(clip, name)).all(), (path, name)
        assert clip.joint_names == [j["name"] for j in info["joints"]]
        assert clip.parents.tolist() == [j["parent"] for j in info["joints"]]
        assert clip.end_sites.tolist() == [j["end_site"] for j in info["joints"]]
        np.testing.assert_array_equal(clip.offsets, [j["offset_m"] for j in info["joints"]])
        assert clip.fps == info["frame_rate"]["fps"]
        assert clip.floor_height_m == info["floor_height_m"]
        assert clip.trimmed_frames == info["converter_frames"]["count"]
        for side in ("left", "right"):
            for role, index in clip.legs[side].items():
                assert (clip.joint_names[index] if index is not None else "") == info["legs"][side][role]


def test_rotations_are_unit_quaternions_x_y_z_w(walk):
    q = walk.rotations
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12)
    # End sites have no channels: the identity, (0, 0, 0, 1) with w last. (The forward
    # kinematics test below reads every quaternion in this order.)
    assert (q[:, walk.end_sites] == [0.0, 0.0, 0.0, 1.0]).all()


def test_positions_are_the_forward_kinematics_of_rotations_and_translations(clips):
    for path, clip in clips.items():
        q, t, parents = clip.rotations, clip.translations, clip.parents
        frames, joints = q.shape[:2]
        global_r = np.zeros((frames, joints, 3, 3))
        global_p = np.zeros((frames, joints, 3))
        for j in range(joints):
            local = quaternion_matrices(q[:, j])
            if parents[j] < 0:
                global_r[:, j], global_p[:, j] = local, t[:, j]
            else:
                p = parents[j]
                global_r[:, j] = global_r[:, p] @ local
                global_p[:, j] = global_p[:, p] + np.einsum("fab,fb->fa", global_r[:, p], t[:, j])
        np.testing.assert_allclose(clip.positions, global_p, atol=1e-9, err_msg=str(path))


@pytest.mark.parametrize("path", [p for p in CLIPS if p.suffix == ".bvh"], ids=lambda p: p.name)
def test_positions_match_the_file_read_independently(clips, path):
    clip = clips[path]
    assert clip.up == "y"
    file_positions = bvh_positions(path)
    expected = clip.unit_m * file_positions[clip.trimmed_frames:]
    assert expected.shape == clip.positions.shape
    np.testing.assert_allclose(clip.positions, expected, atol=1e-9)


def test_arrays_are_read_only_views_that_keep_the_clip_alive():
    clip = footfall.read(WALK)
    positions, rotations = clip.positions, clip.rotations
    assert np.shares_memory(positions, clip.positions), "a second access views the same memory: no copy"
    assert not positions.flags.writeable and not rotations.flags.writeable
    with pytest.raises(ValueError):
        positions[0, 0, 0] = 1.0
    assert re.match(r"<footfall\.Clip '.*16_05\.bvh': 295 frames x 38 joints at 120\.0", repr(clip))
    first = positions[10].copy()
    del clip
    np.testing.assert_array_equal(positions[10], first)


def test_options_override_what_the_file_says():
    default = footfall.read(WALK)
    assert default.trimmed_frames == 1
    untrimmed = footfall.read(WALK, trim=0, fps=60)
    assert untrimmed.num_frames == default.num_frames + 1 == untrimmed.declared_frames
    assert untrimmed.fps == 60.0
    np.testing.assert_array_equal(untrimmed.rotations[1:], default.rotations)
    in_cm = footfall.read(WALK, unit_m="cm")
    assert in_cm.unit_m == 0.01
    np.testing.assert_allclose(in_cm.positions, default.positions * 0.01 / default.unit_m, atol=1e-12)
    z_up = footfall.read(WALK, up="z")
    assert z_up.up == "z"
    mapped = footfall.read(WALK, joint_map={"left.hip": "LeftUpLeg"})
    assert mapped.legs == default.legs


def test_amc_reads_with_its_asf():
    amc = next(p for p in CLIPS if p.suffix == ".amc")
    by_layout = footfall.read(amc)
    named = footfall.read(amc, skeleton=amc.parent / "02.asf")
    assert by_layout.format == named.format == "asf-amc"
    np.testing.assert_array_equal(by_layout.positions, named.positions)


@pytest.mark.parametrize(
    "name, code",
    [("bad_number.bvh", "bad_number"), ("non_finite_motion.bvh", "non_finite"), ("unexpected_end.bvh", "unexpected_end")],
)
def test_bad_files_raise_with_path_line_and_column(name, code):
    path = str(FIXTURES / "bvh" / "bad" / name)
    with pytest.raises(footfall.Error) as caught:
        footfall.read(path)
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.path, e.code) == (path, code)
    assert e.line > 0
    assert str(e).startswith(f"{path}:{e.line}:")
    # The same compiler-style line the CLI prints.
    printed = cli("inspect", path, check=False).stderr
    assert str(e) in printed


def test_a_truncated_clip_raises_at_its_end(tmp_path):
    text = WALK.read_text()
    cut = tmp_path / "cut.bvh"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(footfall.Error) as caught:
        footfall.read(cut)
    assert caught.value.path == str(cut) and caught.value.line > 0


def test_a_missing_file_is_a_file_error():
    with pytest.raises(footfall.FileError) as caught:
        footfall.read("no/such/clip.bvh")
    assert isinstance(caught.value, OSError) and isinstance(caught.value, footfall.Error)
    assert caught.value.code == "io" and caught.value.path == "no/such/clip.bvh"


@pytest.mark.parametrize(
    "options, message",
    [
        ({"up": "w"}, "up: expected one of y, z, -y, -z, x, -x"),
        ({"unit_m": "furlong"}, "unknown unit 'furlong'"),
        ({"unit_m": -1.0}, ""),
        ({"fps": 0.0}, "fps"),
        ({"trim": -1}, "trim"),
        ({"joint_map": {"left.hip": "NoSuchJoint"}}, "NoSuchJoint"),
    ],
)
def test_bad_options_raise(options, message):
    with pytest.raises(footfall.Error) as caught:
        footfall.read(WALK, **options)
    assert message in str(caught.value)


# ---- an independent reader: BVH text -> global positions in file units -------------------

def bvh_positions(path):
    """Frames x joints x 3 global positions (file units) of a BVH file, end sites included,
    in declaration order: the file's channels in their order, offsets plus position channels."""
    tokens = path.read_text().split()
    joints = []  # (parent, offset, channels)
    stack, i = [], 0
    while tokens[i] != "MOTION":
        tok = tokens[i]
        if tok in ("ROOT", "JOINT"):
            joints.append([stack[-1] if stack else -1, None, []])
            i += 2
        elif tok == "End":
            joints.append([stack[-1], None, []])
            i += 2
        elif tok == "{":
            stack.append(len(joints) - 1)
            i += 1
        elif tok == "}":
            stack.pop()
            i += 1
        elif tok == "OFFSET":
            joints[stack[-1]][1] = np.array([float(v) for v in tokens[i + 1 : i + 4]])
            i += 4
        elif tok == "CHANNELS":
            n = int(tokens[i + 1])
            joints[stack[-1]][2] = tokens[i + 2 : i + 2 + n]
            i += 2 + n
        else:
            i += 1
    frames = int(tokens[tokens.index("Frames:") + 1])
    start = tokens.index("Time:") + 2
    values = np.array(tokens[start:], dtype=float).reshape(frames, -1)

    axes = {"X": 0, "Y": 1, "Z": 2}
    column = 0
    global_r = np.zeros((frames, len(joints), 3, 3))
    global_p = np.zeros((frames, len(joints), 3))
    for j, (parent, offset, channels) in enumerate(joints):
        local_r = np.broadcast_to(np.eye(3), (frames, 3, 3)).copy()
        local_t = np.broadcast_to(offset, (frames, 3)).copy()
        for name in channels:
            v = values[:, column]
            column += 1
            axis = axes[name[0].upper()]
            if name.lower().endswith("position"):
                local_t[:, axis] += v
            else:
                local_r = local_r @ axis_matrices(axis, np.radians(v))
        if parent < 0:
            global_r[:, j], global_p[:, j] = local_r, local_t
        else:
            global_r[:, j] = global_r[:, parent] @ local_r
            global_p[:, j] = global_p[:, parent] + np.einsum("fab,fb->fa", global_r[:, parent], local_t)
    assert column == values.shape[1]
    return global_p


def axis_matrices(axis, angles_rad):
    c, s = np.cos(angles_rad), np.sin(angles_rad)
    m = np.zeros((len(angles_rad), 3, 3))
    a, b = [(1, 2), (2, 0), (0, 1)][axis]
    m[:, axis, axis] = 1.0
    m[:, a, a], m[:, a, b], m[:, b, a], m[:, b, b] = c, -s, s, c
    return m


def quaternion_matrices(q):
    """Rotation matrices of frames x 4 quaternions in (x, y, z, w) order."""
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def test_the_independent_reader_reads_a_hand_made_file(tmp_path):
    # Two joints: the child 1 unit along the parent's X; the parent turns 90 degrees about Z,
    # so the child lands on +Y. Checks the helper itself, so the comparison above means something.
    f = tmp_path / "two.bvh"
    f.write_text(
        "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
        " JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
        "  End Site\n  {\n   OFFSET 0 0 2\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n"
        "5 0 0 90 0 0 0 0 0\n"
    )
    np.testing.assert_allclose(bvh_positions(f)[0], [[5, 0, 0], [5, 1, 0], [5, 1, 2]], atol=1e-12)
