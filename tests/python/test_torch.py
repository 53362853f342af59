"""footfall.torch.MotionDataset (docs/python.md, "Training with PyTorch") on real runs.

A run of two bundled clips x two targets x two methods, with the npz and humanml3d
artefacts, at the clips' own frame rates (so augmentation can re-read them). Every window,
feature, mask and conditioning value is checked against the run's files read with numpy;
determinism against DataLoader workers; augmentation against retarget() and the seed.
The example of docs/python.md (tools/python/examples/train_tiny.py) runs on the demo.
"""

import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import footfall
from conftest import SOURCE_DIR, WALK, run_two_clips

torch = pytest.importorskip("torch")
from footfall.torch import MotionDataset, collate  # noqa: E402

CONFIG = """\
version: 1
inputs:
  roots: [in]
retarget:
  targets:
    - preset: paper-table1
    - name: augment
      sample: {count: 1, seed: 7}
  methods: [copy, limb-vector]
outputs:
  dir: out
  artefacts: [npz, humanml3d]
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    base = tmp_path_factory.mktemp("torch")
    _, manifest = run_two_clips(base, CONFIG)
    assert manifest["counts"]["converted"] == 2
    return base / "out"


def expected_windows(frames, window, stride, pad=True):
    if frames < window:
        return [0] if pad else []
    return list(range(0, frames - window + 1, stride))


def npz_items(out):
    return sorted(out.glob("**/motion.npz"))


def test_import_footfall_does_not_import_torch():
    code = "import sys; sys.modules['torch'] = None; import footfall; print(footfall.__version__)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == footfall.__version__


@pytest.mark.parametrize("window,stride", [(32, 16), (64, 64), (100, 7)])
def test_positions_windows_cover_every_item_of_the_manifest(run, window, stride):
    data = MotionDataset(run, features="positions", window=window, stride=stride)
    files = npz_items(run)
    assert len(data.items) == len(files) == 2 * 2 * 2
    expected = 0
    for f in files:
        with np.load(f) as z:
            expected += len(expected_windows(z["positions"].shape[0], window, stride))
    assert len(data) == expected
    starts = {}
    for i in range(len(data)):
        s = data[i]
        assert s["features"].dtype == torch.float32 and s["mask"].dtype == torch.bool
        assert s["index"] == i
        starts.setdefault((s["clip_id"], s["target"], s["method"]), []).append(s["start"])
    for f in files:
        target, method = f.parts[-3], f.parts[-2]
        clip_id = "/".join(f.relative_to(run).parts[:-3])
        with np.load(f) as z:
            frames = z["positions"].shape[0]
        assert starts[(clip_id, target, method)] == expected_windows(frames, window, stride)


def test_humanml3d_windows_come_from_the_index_rows(run):
    data = MotionDataset(run, features="humanml3d", window=24, stride=10)
    vecs = sorted((run / "humanml3d" / "new_joint_vecs").glob("*.npy"))
    assert len(data.items) == len(vecs) == 8
    assert len(data) == sum(len(expected_windows(np.load(v).shape[0], 24, 10)) for v in vecs)
    assert data[0]["features"].shape == (24, 263)


def test_short_clips_are_padded_with_a_mask_or_dropped(run):
    # 02_03 (173 frames at 120 fps) is shorter than 200; 16_05 (295) is not.
    data = MotionDataset(run, features="positions", window=200, stride=200)
    short = [data[i] for i in range(len(data)) if data[i]["clip_id"] == "02_03"]
    assert len(short) == 4
    for s in short:
        assert s["start"] == 0
        with np.load(run / "02_03" / s["target"] / s["method"] / "motion.npz") as z:
            p = z["positions"]
        n = p.shape[0]
        assert n < 200
        assert s["mask"][:n].all() and not s["mask"][n:].any()
        assert np.array_equal(s["features"][:n].numpy(), p.reshape(n, -1))
        assert not s["features"][n:].any()
    dropped = MotionDataset(run, features="positions", window=200, stride=200, pad=False)
    assert len(dropped) == len(data) - 4
    assert all(dropped[i]["mask"].all() for i in range(len(dropped)))


def test_humanml3d_features_are_normalised_with_the_runs_mean_and_std(run):
    data = MotionDataset(run, features="humanml3d", window=16, stride=16)
    mean = np.load(run / "humanml3d" / "Mean.npy")
    std = np.load(run / "humanml3d" / "Std.npy")
    item = "16_05+augment-0+limb-vector-robust"
    x = np.load(run / "humanml3d" / "new_joint_vecs" / f"{item}.npy")
    found = 0
    for i in range(len(data)):
        s = data[i]
        if (s["clip_id"], s["target"], s["method"]) != ("16_05", "augment-0", "limb-vector-robust"):
            continue
        start = s["start"]
        want = (x[start:start + 16] - mean) / std
        np.testing.assert_allclose(s["features"].numpy(), want, rtol=0, atol=1e-6)
        assert s["mask"].all()
        found += 1
    assert found == x.shape[0] // 16
    # The raw rows are not the normalised ones (the test would pass without normalising otherwise).
    assert np.abs(x[:16] - (x[:16] - mean) / std).max() > 0.1


def test_conditioning_matches_the_npz(run):
    data = MotionDataset(run, features="humanml3d", window=16, stride=16)
    seen = set()
    for i in range(len(data)):
        s = data[i]
        key = (s["clip_id"], s["target"], s["method"])
        with np.load(run / s["clip_id"] / s["target"] / s["method"] / "motion.npz") as z:
            assert str(z["clip_id"]) == s["clip_id"] and str(z["target_name"]) == s["target"]
            assert str(z["method"]) == s["method"]
            lengths = np.sqrt((z["offsets"].astype(np.float64) ** 2).sum(1))
            np.testing.assert_allclose(s["bone_lengths"].numpy(), lengths, rtol=1e-6, atol=0)
            assert s["bone_lengths"].shape == (len(z["joint_names"]),)
            assert s["scale"].item() == pytest.approx(float(z["scale"]), rel=1e-6)
        seen.add(key)
    assert len(seen) == 8
    # The bodies differ: conditioning that did not come from each item's file would not.
    scales = {data[i]["target"]: data[i]["scale"].item() for i in range(len(data)) if data[i]["clip_id"] == "16_05"}
    assert scales["paper-table1"] != scales["augment-0"]


def test_split_takes_the_runs_split_files(run):
    every = MotionDataset(run, features="humanml3d", window=16)
    ids = {}
    for split in ("train", "val", "test"):
        listed = (run / "humanml3d" / f"{split}.txt").read_text().split()
        data = MotionDataset(run, features="positions", window=16, split=split)
        got = {f"{i['clip_id']}+{i['target']}+{i['method']}" for i in data.items}
        assert got == set(listed)
        ids[split] = got
    assert sum(len(v) for v in ids.values()) == len(every.items)


def batches(data, workers, seed=3):
    loader = torch.utils.data.DataLoader(data, batch_size=5, shuffle=True, num_workers=workers, collate_fn=collate,
                                         generator=torch.Generator().manual_seed(seed))
    return list(loader)


def assert_same_batches(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.keys() == y.keys()
        for k in x:
            if isinstance(x[k], torch.Tensor):
                assert torch.equal(x[k], y[k]), k
            else:
                assert x[k] == y[k], k


def test_dataloader_workers_give_the_same_batches(run):
    data = MotionDataset(run, features="humanml3d", window=16, stride=8)
    data[0]  # a cache in the parent process must not reach the workers' results
    a, b = batches(data, 0), batches(data, 2)
    assert_same_batches(a, b)
    c = batches(data, 0, seed=4)
    assert any(not torch.equal(x["index"], y["index"]) for x, y in zip(a, c))


def test_augment_workers_give_the_same_batches(run):
    data = MotionDataset(run, features="positions", window=64, stride=64, augment={}, seed=11)
    subset = torch.utils.data.Subset(data, list(range(0, len(data), 3)))
    assert_same_batches(batches(subset, 0), batches(subset, 2))


def test_augment_draws_a_new_body_per_index_the_same_for_the_same_seed(run):
    plain = MotionDataset(run, features="positions", window=64, stride=64)
    a = MotionDataset(run, features="positions", window=64, stride=64, augment={"uniform_min": 0.8}, seed=5)
    b = MotionDataset(run, features="positions", window=64, stride=64, augment={"uniform_min": 0.8}, seed=5)
    c = MotionDataset(run, features="positions", window=64, stride=64, augment={"uniform_min": 0.8}, seed=6)
    assert len(a) == len(plain)
    bodies = [a.body(i) for i in range(len(a))]
    assert len(set(bodies)) == len(bodies)
    for i in (0, 1, len(a) - 1):
        sa, sb, sc, sp = a[i], b[i], c[i], plain[i]
        assert a.body(i) == b.body(i) != c.body(i)
        assert torch.equal(sa["features"], sb["features"]) and torch.equal(sa["bone_lengths"], sb["bone_lengths"])
        assert not torch.equal(sa["features"], sc["features"])
        assert not torch.equal(sa["bone_lengths"], sp["bone_lengths"])
        assert sa["features"].shape == sp["features"].shape and torch.equal(sa["mask"], sp["mask"])
        # The window's body is the sampled spec, retargeted with the item's method.
        features, lengths, scale = a.retargeted(a.windows[i][0], a.body(i))
        start = sa["start"]
        assert np.array_equal(sa["features"].numpy()[sa["mask"].numpy()], features[start:start + 64])
        assert sa["scale"].item() == scale
    a.set_epoch(1)
    assert a.body(0) != b.body(0)


def test_retargeting_onto_the_items_own_target_reproduces_its_file(run):
    data = MotionDataset(run, features="positions", window=16)
    specs = {t["name"]: t["spec"].split(": ")[-1] for t in data.manifest["targets"]}
    for i, item in enumerate(data.items):
        features, lengths, scale = data.retargeted(i, specs[item["target"]])
        with np.load(run / item["npz"]) as z:
            p = z["positions"]
            assert np.array_equal(features, p.reshape(p.shape[0], -1)), item["npz"]
            assert scale == np.float32(z["scale"])
        assert np.array_equal(lengths, data._load(i)["bone_lengths"])


def test_augment_refuses_a_resampled_run(tmp_path):
    (tmp_path / "in").mkdir()
    shutil.copy(WALK, tmp_path / "in")
    config = tmp_path / "run.yaml"
    config.write_text(CONFIG.replace("outputs:", "normalise:\n  resample_fps: 30\noutputs:"))
    footfall.run(config, threads=2)
    data = MotionDataset(tmp_path / "out", features="positions", window=16, augment={})
    with pytest.raises(ValueError, match="resample_fps"):
        data[0]


def test_bad_arguments_are_clear_errors(run, tmp_path):
    with pytest.raises(ValueError, match="features"):
        MotionDataset(run, features="rotations")
    with pytest.raises(ValueError, match="split"):
        MotionDataset(run, split="dev")
    with pytest.raises(ValueError, match="augment"):
        MotionDataset(run, features="humanml3d", augment={})
    shutil.copy(run / "manifest.json", tmp_path / "manifest.json")
    with pytest.raises(ValueError, match="index.csv"):
        MotionDataset(tmp_path, features="humanml3d")


def test_the_training_example_runs_with_two_workers(tmp_path):
    example = SOURCE_DIR / "tools" / "python" / "examples" / "train_tiny.py"
    done = subprocess.run([sys.executable, str(example), "--out", str(tmp_path / "demo"), "--steps", "3"],
                          capture_output=True, text=True, env=os.environ, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert [line.split()[:2] for line in lines[:3]] == [["step", "1"], ["step", "2"], ["step", "3"]]
    assert lines[-1].startswith("trained 3 steps")
    assert (tmp_path / "demo" / "humanml3d" / "Mean.npy").exists()
    assert pathlib.Path(tmp_path / "demo" / "manifest.json").exists()
