"""The humanml3d artefact (docs/python.md, "The humanml3d artefact").

A run writes OUT/humanml3d/ for real clips of every naming with a preset (data/, and
../shared/data when present: cgspeed and 3dsMax CMU BVH, CMU ASF/AMC, Bandai Namco) onto two
targets. Checked: the layout, index and splits; joints/ against the npz artefact of the same
run; new_joint_vecs, new_joints and Mean/Std against HumanML3D's own code run on the
artefact's joints/ (../shared/reference/humanml3d, skipped when absent); the corpus files
after an incremental and an --only run against a full run's; bytes at any thread count.
"""

import csv
import os
import shutil
import subprocess

import numpy as np
import pytest

import footfall
from conftest import DATA, cli
from test_humanml3d import REFERENCE, REFERENCE_PYTHON, SHARED_DATA, TOLERANCE

CONFIG = """\
version: 1
inputs:
  roots: [in]
  files:
    - {{match: "**/75_*.bvh", fps: 60}}
retarget:
  targets:
    - preset: paper-table1
    - name: tall
      segments: {{uniform: 1.1, shin: 1.05}}
  methods: [limb-vector]
normalise:
  resample_fps: {fps}
outputs:
  dir: out
  artefacts: [npz, humanml3d]
  humanml3d:
    split_seed: 7
    val_fraction: 0.2
    test_fraction: 0.3
{extra}"""

SPLITS = ("train", "val", "test")


def library(folder):
    """Copies clips of every preset's naming into folder (the 3dsMax BVH, not the Daz ones:
    Daz has no preset)."""
    picks = [(DATA / "cmu-bvh", "*.bvh"), (DATA / "cmu-bvh-alt", "*_max.bvh"), (DATA / "cmu-asf-amc", "*")]
    if SHARED_DATA.is_dir():
        picks += [(SHARED_DATA / "cmu-bvh", "*.bvh"), (SHARED_DATA / "cmu-bvh-alt", "*_max.bvh"),
                  (SHARED_DATA / "cmu-asf-amc", "*"), (SHARED_DATA / "bandai-namco", "*.bvh")]
    for src, pattern in picks:
        dst = folder / (("shared-" if src.parent == SHARED_DATA else "") + src.name)
        dst.mkdir(parents=True, exist_ok=True)
        for f in sorted(src.glob(pattern)):
            if f.suffix in (".bvh", ".asf", ".amc"):
                shutil.copy(f, dst)


def make_run(base, fps="none", extra="", threads=2):
    base.mkdir(parents=True, exist_ok=True)
    if not (base / "in").exists():
        library(base / "in")
    config = base / "run.yaml"
    config.write_text(CONFIG.format(fps=fps, extra=extra))
    manifest = footfall.run(config, threads=threads)
    return config, manifest


def read_index(out):
    with open(out / "humanml3d" / "index.csv", newline="") as f:
        return list(csv.DictReader(f))


def humanml3d_files(out):
    root = out / "humanml3d"
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def own(tmp_path_factory):
    base = tmp_path_factory.mktemp("hml3d")
    config, manifest = make_run(base)
    return base, config, manifest


def test_the_folder_is_laid_out_as_humanml3ds(own):
    base, _, manifest = own
    out = base / "out"
    index = read_index(out)
    converted = [c for c in manifest["clips"] if c["status"] == "converted"]
    assert manifest["counts"]["failed"] == 0 and len(converted) >= 5
    assert len(index) == len(converted) * 2
    assert list(index[0]) == ["id", "source_clip", "target", "method", "mirrored", "frames"]
    ids = [row["id"] for row in index]
    assert len(set(ids)) == len(ids)
    for row in index:
        joints = np.load(out / "humanml3d" / "joints" / f"{row['id']}.npy")
        vecs = np.load(out / "humanml3d" / "new_joint_vecs" / f"{row['id']}.npy")
        new_joints = np.load(out / "humanml3d" / "new_joints" / f"{row['id']}.npy")
        assert joints.dtype == vecs.dtype == new_joints.dtype == np.float32
        assert joints.shape == (int(row["frames"]), 22, 3)
        assert vecs.shape == (len(joints) - 1, 263) and new_joints.shape == (len(joints) - 1, 22, 3)
        assert row["mirrored"] == "false" and row["method"] == "limb-vector-robust"
        assert row["id"] == f"{row['source_clip'].replace('/', '+')}+{row['target']}+{row['method']}"
        # Each file is listed in its clip's manifest entry, so stale housekeeping knows it.
        clip = next(c for c in manifest["clips"] if c["id"] == row["source_clip"])
        listed = {o["path"] for o in clip["outputs"]}
        for sub in ("joints", "new_joints", "new_joint_vecs"):
            assert f"humanml3d/{sub}/{row['id']}.npy" in listed
    mean, std = np.load(out / "humanml3d" / "Mean.npy"), np.load(out / "humanml3d" / "Std.npy")
    assert mean.shape == std.shape == (263,) and mean.dtype == np.float32
    rows = np.concatenate([np.load(out / "humanml3d" / "new_joint_vecs" / f"{i}.npy") for i in ids])
    np.testing.assert_allclose(mean, rows.mean(0), atol=1e-5)


def test_the_split_keeps_every_body_of_a_clip_together_and_covers_every_id(own):
    base, _, _ = own
    out = base / "out" / "humanml3d"
    index = read_index(base / "out")
    split_of = {}
    for name in SPLITS:
        for line in (out / f"{name}.txt").read_text().splitlines():
            assert line not in split_of, line
            split_of[line] = name
    assert set(split_of) == {row["id"] for row in index}
    by_clip = {}
    for row in index:
        by_clip.setdefault(row["source_clip"], set()).add(split_of[row["id"]])
    assert all(len(s) == 1 for s in by_clip.values())
    used = {next(iter(s)) for s in by_clip.values()}
    assert used == set(SPLITS), used  # 0.5 / 0.2 / 0.3 over this many clips uses all three


def test_joints_are_the_runs_own_positions_at_20_fps(tmp_path):
    # Resampled to 20 fps by the run, joints/ are the npz artefact's positions at the
    # joint map's joints (cgspeed preset: the test table of test_humanml3d.py).
    from test_humanml3d import JOINT_MAPS
    _, manifest = make_run(tmp_path, fps=20)
    out = tmp_path / "out"
    checked = 0
    for row in read_index(out):
        if not row["source_clip"].startswith("cmu-bvh/"):
            continue
        z = np.load(out / row["source_clip"] / row["target"] / row["method"] / "motion.npz")
        names = list(z["joint_names"])
        expected = z["positions"][:, [names.index(n) for n in JOINT_MAPS["cmu-bvh"]]]
        joints = np.load(out / "humanml3d" / "joints" / f"{row['id']}.npy")
        assert float(z["mocap_framerate"]) == 20.0
        np.testing.assert_array_equal(joints, expected)
        checked += 1
    assert checked >= 6


def test_a_clip_at_120_fps_is_resampled_to_20(own):
    base, _, _ = own
    out = base / "out"
    row = next(r for r in read_index(out) if r["source_clip"] == "cmu-bvh/16_05")
    z = np.load(out / row["source_clip"] / row["target"] / row["method"] / "motion.npz")
    assert float(z["mocap_framerate"]) == pytest.approx(120.0, rel=1e-5)  # the header's 0.0083333 s
    joints = np.load(out / "humanml3d" / "joints" / f"{row['id']}.npy")
    assert len(joints) == (len(z["positions"]) - 1) // 6 + 1
    names = list(z["joint_names"])
    # Every sixth frame, where the 20 fps grid meets a source frame (within the header's
    # rounding of 1/120 s, 2e-7 s a frame): slerp at the frame itself.
    np.testing.assert_allclose(joints[:, 0], z["positions"][::6, names.index("Hips")], atol=1e-4)


REFERENCE_DRIVER = r"""
import os, sys, numpy as np
sys.path.insert(0, sys.argv[1])
import hml3d_features as h
src, out = sys.argv[2], sys.argv[3]
offsets = np.load(sys.argv[4]) if len(sys.argv) > 4 else None
os.makedirs(os.path.join(out, "vecs")); os.makedirs(os.path.join(out, "joints"))
for n in sorted(os.listdir(src)):
    vecs, new_joints, _ = h.process(np.load(os.path.join(src, n)), offsets)
    np.save(os.path.join(out, "vecs", n), vecs)
    np.save(os.path.join(out, "joints", n), new_joints)
"""


def require_reference():
    if not (REFERENCE / "hml3d_features.py").is_file():
        pytest.skip(f"{REFERENCE} is absent; set FOOTFALL_SHARED_REFERENCE to run")
    if subprocess.run([REFERENCE_PYTHON, "-c", "import torch, scipy"], capture_output=True).returncode != 0:
        pytest.skip(f"{REFERENCE_PYTHON} lacks torch or scipy (Debian: python3-torch python3-scipy)")


def reference_on(joints_dir, work, offsets=None):
    require_reference()
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    args = [REFERENCE_PYTHON, "-c", REFERENCE_DRIVER, str(REFERENCE), str(joints_dir), str(work)]
    subprocess.run(args + ([str(offsets)] if offsets is not None else []), check=True, env=env)
    subprocess.run([REFERENCE_PYTHON, str(REFERENCE / "hml3d_mean_std.py"), str(work / "vecs"), str(work)],
                   check=True, env=env, capture_output=True)
    return work


def compare_with_reference(out, ref):
    hml = out / "humanml3d"
    worst_vecs = worst_joints = 0.0
    names = sorted(p.name for p in (hml / "joints").iterdir())
    for name in names:
        worst_vecs = max(worst_vecs, float(np.abs(np.load(hml / "new_joint_vecs" / name) - np.load(ref / "vecs" / name)).max()))
        worst_joints = max(worst_joints, float(np.abs(np.load(hml / "new_joints" / name) - np.load(ref / "joints" / name)).max()))
    d_mean = float(np.abs(np.load(hml / "Mean.npy") - np.load(ref / "Mean.npy")).max())
    d_std = float(np.abs(np.load(hml / "Std.npy") - np.load(ref / "Std.npy")).max())
    print(f"\n{len(names)} items: new_joint_vecs {worst_vecs:.2e}  new_joints {worst_joints:.2e}  "
          f"Mean {d_mean:.2e}  Std {d_std:.2e}")
    assert max(worst_vecs, worst_joints, d_mean, d_std) < TOLERANCE


def test_features_and_statistics_agree_with_humanml3d_on_the_artefacts_joints(own, tmp_path):
    base, _, _ = own
    compare_with_reference(base / "out", reference_on(base / "out" / "humanml3d" / "joints", tmp_path / "ref"))


def test_uniform_proportions_agree_with_humanml3d_on_the_given_skeleton(own, tmp_path):
    base, _, _ = own
    # The uniform skeleton as HumanML3D takes its clip 000021's: frame 0 of a joints file.
    first = sorted((base / "out" / "humanml3d" / "joints").iterdir())[0]
    skeleton = tmp_path / "skeleton.npy"
    shutil.copy(first, skeleton)
    run_dir = tmp_path / "uniform"
    run_dir.mkdir()
    shutil.copytree(base / "in", run_dir / "in")
    make_run(run_dir, extra=f"    proportions: uniform\n    skeleton: {skeleton}\n")
    out = run_dir / "out"
    # joints/ stay the targets' own; the rows are on the given skeleton.
    assert humanml3d_files(out)[f"joints/{first.name}"] == first.read_bytes()
    assert humanml3d_files(out)[f"new_joint_vecs/{first.name}"] != (base / "out" / "humanml3d" / "new_joint_vecs" / first.name).read_bytes()
    require_reference()
    offsets = tmp_path / "offsets.npy"  # HumanML3D's own computation of the skeleton's offsets
    subprocess.run([REFERENCE_PYTHON, str(REFERENCE / "hml3d_features.py"), "offsets", str(skeleton), str(offsets)],
                   check=True, capture_output=True, env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
    compare_with_reference(out, reference_on(out / "humanml3d" / "joints", tmp_path / "ref", offsets))


def test_corpus_files_are_recomputed_from_disk_by_incremental_and_only_runs(own, tmp_path):
    base, _, _ = own
    full = humanml3d_files(base / "out")
    # Incremental: half the corpus first, then all of it with the first half up to date.
    run_dir = tmp_path / "inc"
    shutil.copytree(base / "in", run_dir / "in")
    moved = tmp_path / "later"
    moved.mkdir()
    for f in sorted((run_dir / "in" / "cmu-bvh").glob("*.bvh"))[1:]:
        shutil.move(f, moved / f.name)
    make_run(run_dir, extra="run:\n  incremental: true\n")
    for f in moved.iterdir():
        shutil.move(f, run_dir / "in" / "cmu-bvh" / f.name)
    _, manifest = make_run(run_dir, extra="run:\n  incremental: true\n")
    assert manifest["counts"]["skipped"] > 0 and manifest["counts"]["converted"] > 0
    assert humanml3d_files(run_dir / "out") == full
    # --only: one clip re-run, the corpus files rewritten for the whole corpus.
    config = run_dir / "run.yaml"
    clip = run_dir / "in" / "cmu-bvh" / "16_05.bvh"
    cli("run", config, "--only", clip)
    assert humanml3d_files(run_dir / "out") == full


def test_outputs_are_byte_identical_at_one_thread(own, tmp_path):
    base, config, _ = own
    footfall.run(config, out=tmp_path / "one", threads=1)
    assert humanml3d_files(tmp_path / "one") == humanml3d_files(base / "out")


@pytest.mark.parametrize("joint_map", ["auto", "bandai"])
def test_a_skeleton_the_joint_map_does_not_fit_fails_its_clip_alone(tmp_path, joint_map):
    (tmp_path / "in").mkdir()
    shutil.copy(DATA / "cmu-bvh" / "16_05.bvh", tmp_path / "in")
    daz = SHARED_DATA / "cmu-bvh-alt" / "05_20_daz.bvh"  # no preset has the Daz names
    if joint_map == "auto":
        if not daz.is_file():
            pytest.skip("../shared/data is absent")
        shutil.copy(daz, tmp_path / "in")
    config = tmp_path / "run.yaml"
    config.write_text(CONFIG.format(fps="none", extra=f"    joint_map: {joint_map}\n"))
    with pytest.raises(footfall.RunError) as caught:
        footfall.run(config, threads=1)
    manifest = caught.value.manifest
    failed = [c for c in manifest["clips"] if c["status"] == "failed"]
    assert len(failed) == 1 and "humanml3d" in str(caught.value) and "joint" in str(caught.value)
    assert "outputs.humanml3d.joint_map" in failed[0]["error"]["message"] or "lacks" in failed[0]["error"]["message"]
    # The failed clip left nothing; the index lists only the converted ones.
    assert not (tmp_path / "out" / failed[0]["id"]).exists()
    assert {r["source_clip"] for r in read_index(tmp_path / "out")} == {
        c["id"] for c in manifest["clips"] if c["status"] == "converted"}


def test_config_errors_name_the_key(tmp_path):
    config = tmp_path / "run.yaml"
    (tmp_path / "in").mkdir()
    for extra, needle in [("    joint_map: cmu-bvx\n", "did you mean 'cmu-bvh'"),
                          ("    proportions: uniform\n", "needs the skeleton"),
                          ("    joint_map: {pelvis: Hips}\n", "missing left_hip"),
                          (f"    proportions: uniform\n    skeleton: {tmp_path / 'none.npy'}\n", "uniform skeleton")]:
        config.write_text(CONFIG.format(fps="none", extra=extra))
        with pytest.raises(footfall.Error) as caught:
            footfall.run(config)
        assert caught.value.code == "config" and needle in str(caught.value), str(caught.value)
        assert "outputs.humanml3d" in str(caught.value)
