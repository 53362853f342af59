"""footfall.humanml3d() against HumanML3D's own code (docs/humanml3d.md).

The reference is HumanML3D's unchanged scripts with a thin driver, read at test time from
../shared/reference/humanml3d (FOOTFALL_SHARED_REFERENCE names another folder holding
humanml3d/); nothing of it is in the project. It needs Debian's python3 with python3-torch
and python3-scipy. Clips: the bundled data/ and ../shared/data (FOOTFALL_SHARED_DATA), as
22 SMPL-like joints by a joint-name table per naming, resampled to 20 fps. Without the
reference or its packages the tests skip.
"""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import footfall
from conftest import SOURCE_DIR

REFERENCE = pathlib.Path(os.environ.get("FOOTFALL_SHARED_REFERENCE", SOURCE_DIR.parent / "shared" / "reference")) / "humanml3d"
SHARED_DATA = pathlib.Path(os.environ.get("FOOTFALL_SHARED_DATA", SOURCE_DIR.parent / "shared" / "data"))
REFERENCE_PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
TOLERANCE = 1e-4

# HumanML3D's 22 joints (pelvis, left_hip, right_hip, spine1, left_knee, right_knee, spine2,
# left_ankle, right_ankle, spine3, left_foot, right_foot, neck, left_collar, right_collar,
# head, left_shoulder, right_shoulder, left_elbow, right_elbow, left_wrist, right_wrist) by
# name in each naming. Only a test's table: distinct, non-coincident points for every joint.
JOINT_MAPS = {
    "cmu-bvh": ["Hips", "LeftUpLeg", "RightUpLeg", "Spine", "LeftLeg", "RightLeg", "Spine1", "LeftFoot",
                "RightFoot", "Neck1", "LeftToeBase", "RightToeBase", "Head", "LeftShoulder", "RightShoulder",
                "Head_End", "LeftArm", "RightArm", "LeftForeArm", "RightForeArm", "LeftHand", "RightHand"],
    "cmu-max": ["Hips", "LeftHip", "RightHip", "Chest", "LeftKnee", "RightKnee", "Chest2", "LeftAnkle",
                "RightAnkle", "Neck", "LeftToe", "RightToe", "Head", "LeftCollar", "RightCollar", "Head_End",
                "LeftShoulder", "RightShoulder", "LeftElbow", "RightElbow", "LeftWrist", "RightWrist"],
    "cmu-asf": ["root", "lfemur", "rfemur", "upperback", "ltibia", "rtibia", "thorax", "lfoot", "rfoot",
                "upperneck", "ltoes", "rtoes", "head", "lclavicle", "rclavicle", "head_end", "lhumerus",
                "rhumerus", "lradius", "rradius", "lwrist", "rwrist"],
}


def joints_20fps(clip):
    """(naming, frames x 22 x 3 float32 at 20 fps) of a clip, or None if no table fits."""
    names = clip.joint_names
    for naming, table in JOINT_MAPS.items():
        if all(n in names for n in table):
            break
    else:
        return None
    p = np.asarray(clip.positions, dtype=np.float64)[:, [names.index(n) for n in table]]
    src_t = np.arange(clip.num_frames) / clip.fps
    dst_t = np.arange(int((clip.num_frames - 1) / clip.fps * 20.0) + 1) / 20.0
    out = np.empty((len(dst_t), 22, 3))
    for j in range(22):
        for a in range(3):
            out[:, j, a] = np.interp(dst_t, src_t, p[:, j, a])
    return naming, out.astype(np.float32)


def clip_files():
    files = sorted((SOURCE_DIR / "data").glob("**/*.bvh")) + sorted((SOURCE_DIR / "data").glob("**/*.amc"))
    if SHARED_DATA.is_dir():
        files += sorted(SHARED_DATA.glob("**/*.bvh")) + sorted(SHARED_DATA.glob("**/*.amc"))
    return files


# Runs HumanML3D's process_file (own proportions, and on the skeleton of the first clip's
# frame 0 as uniform_skeleton), recover_from_ric and mean_variance on every joints file.
DRIVER = r"""
import os, sys, numpy as np
sys.path.insert(0, sys.argv[1])
import hml3d_features as h
src, out = sys.argv[2], sys.argv[3]
names = sorted(os.listdir(src))
offsets = h.offsets_from_joints(np.load(os.path.join(src, names[0])))
np.save(os.path.join(out, "offsets.npy"), offsets)
for sub in ("own", "uniform"):
    os.makedirs(os.path.join(out, sub, "vecs"))
    os.makedirs(os.path.join(out, sub, "joints"))
for n in names:
    joints = np.load(os.path.join(src, n))
    for sub, off in (("own", None), ("uniform", offsets)):
        vecs, new_joints, _ = h.process(joints, off)
        np.save(os.path.join(out, sub, "vecs", n), vecs)
        np.save(os.path.join(out, sub, "joints", n), new_joints)
"""


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    if not (REFERENCE / "hml3d_features.py").is_file():
        pytest.skip(f"{REFERENCE} is absent; set FOOTFALL_SHARED_REFERENCE to run")
    probe = subprocess.run([REFERENCE_PYTHON, "-c", "import torch, scipy"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip(f"{REFERENCE_PYTHON} lacks torch or scipy (Debian: python3-torch python3-scipy)")
    base = tmp_path_factory.mktemp("humanml3d")
    src = base / "joints"
    src.mkdir()
    inputs = {}
    for path in clip_files():
        kwargs = {}
        if path.suffix == ".amc":
            asf = path.with_name(path.name.split("_")[0] + ".asf")
            kwargs["skeleton"] = str(asf)
        got = joints_20fps(footfall.read(str(path), **kwargs))
        if got is None:
            continue
        name = f"{got[0]}_{path.stem}.npy"
        if name not in inputs:
            inputs[name] = got[1]
            np.save(src / name, got[1])
    ref = base / "reference"
    ref.mkdir()
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    subprocess.run([REFERENCE_PYTHON, "-c", DRIVER, str(REFERENCE), str(src), str(ref)], check=True, env=env)
    for sub in ("own", "uniform"):
        subprocess.run([REFERENCE_PYTHON, str(REFERENCE / "hml3d_mean_std.py"), str(ref / sub / "vecs"),
                        str(ref / sub)], check=True, env=env, capture_output=True)
    return inputs, ref


def max_differences(inputs, ref, sub, uniform_skeleton=None):
    """{clip: (max |vecs diff|, max |new_joints diff|)} and Footfall's feature rows."""
    worst, rows = {}, []
    for name, joints in sorted(inputs.items()):
        vecs, new_joints = footfall.humanml3d(joints, uniform_skeleton=uniform_skeleton)
        ref_vecs = np.load(ref / sub / "vecs" / name)
        ref_joints = np.load(ref / sub / "joints" / name)
        assert vecs.shape == ref_vecs.shape == (len(joints) - 1, 263), name
        assert new_joints.shape == ref_joints.shape == (len(joints) - 1, 22, 3), name
        worst[name] = (float(np.abs(vecs - ref_vecs).max()), float(np.abs(new_joints - ref_joints).max()))
        rows.append(vecs)
    return worst, rows


def report(title, worst):
    print(f"\n{title}: {len(worst)} clips")
    for name, (v, j) in worst.items():
        print(f"  {name:32s} new_joint_vecs {v:.2e}  new_joints {j:.2e}")


def check_stats(ref, sub, rows):
    mean, std = footfall.humanml3d_stats(rows)
    ref_mean, ref_std = np.load(ref / sub / "Mean.npy"), np.load(ref / sub / "Std.npy")
    d_mean, d_std = float(np.abs(mean - ref_mean).max()), float(np.abs(std - ref_std).max())
    print(f"  Mean.npy {d_mean:.2e}  Std.npy {d_std:.2e} over {sum(len(r) for r in rows)} rows")
    assert d_mean < TOLERANCE and d_std < TOLERANCE


def test_features_joints_and_stats_match_humanml3d_with_own_proportions(compared):
    inputs, ref = compared
    assert len(inputs) >= 5
    worst, rows = max_differences(inputs, ref, "own")
    report("own proportions (no uniform_skeleton)", worst)
    assert max(v for v, _ in worst.values()) < TOLERANCE
    assert max(j for _, j in worst.values()) < TOLERANCE
    check_stats(ref, "own", rows)


def test_features_joints_and_stats_match_humanml3d_on_a_uniform_skeleton(compared):
    inputs, ref = compared
    first = sorted(inputs)[0]
    offsets = footfall.humanml3d_offsets(inputs[first][0])
    ref_offsets = np.load(ref / "offsets.npy")
    assert np.abs(offsets - ref_offsets).max() < 1e-6
    worst, rows = max_differences(inputs, ref, "uniform", uniform_skeleton=offsets)
    report(f"uniform_skeleton = frame 0 of {first}", worst)
    assert max(v for v, _ in worst.values()) < TOLERANCE
    assert max(j for _, j in worst.values()) < TOLERANCE
    check_stats(ref, "uniform", rows)


def test_humanml3d_refuses_bad_shapes():
    with pytest.raises(footfall.Error, match="frames x 22 x 3"):
        footfall.humanml3d(np.zeros((10, 21, 3), np.float32))
    with pytest.raises(footfall.Error, match="at least 2 frames"):
        footfall.humanml3d(np.zeros((1, 22, 3), np.float32))
    with pytest.raises(footfall.Error, match="rows x 263"):
        footfall.humanml3d_stats([np.zeros((4, 262), np.float32)])
