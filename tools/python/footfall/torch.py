"""A PyTorch Dataset over a footfall run's output (docs/python.md, "Training with PyTorch").

``MotionDataset(run_dir)`` reads what ``footfall run`` wrote, through its manifest
(``OUT/manifest.json``): the ``npz`` artefact's ``motion.npz`` files and, for
``features="humanml3d"``, the ``humanml3d`` artefact's folder. It cuts every clip x target x
method into windows of ``window`` frames every ``stride`` frames; a clip shorter than a
window gives one window, zero-padded, with ``mask`` False on the padding.

torch is imported here only: ``import footfall`` works without it.
"""

import csv
import hashlib
import json
import pathlib

import numpy as np
import torch

import footfall

FEATURES = ("humanml3d", "positions")
SPLITS = ("train", "val", "test")
NPZ_NAME = "motion.npz"


def _method_of(label):
    """('limb-vector', 'robust') of 'limb-vector-robust'; ('copy', None) of 'copy'."""
    for g in footfall.GROUND_MATCHES:
        if label.endswith("-" + g) and label[: -len(g) - 1] in footfall.METHODS:
            return label[: -len(g) - 1], g
    if label in footfall.METHODS:
        return label, None
    raise ValueError(f"unknown method label {label!r} (methods: {', '.join(footfall.METHODS)})")


def _mix(*values):
    """A 63-bit seed from integers (SplitMix64's finaliser over a SHA-256 of them): the body
    of window i at epoch e under seed s depends on (s, e, i) alone."""
    digest = hashlib.sha256(",".join(str(int(v)) for v in values).encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


def _bone_lengths(offsets):
    """float32 [J]: the norm of each joint's rest offset from its parent (the root's: its
    offset from the origin), from float32 offsets as the npz stores them."""
    return np.linalg.norm(np.asarray(offsets, dtype=np.float32).astype(np.float64), axis=1).astype(np.float32)


class MotionDataset(torch.utils.data.Dataset):
    """Windows of a footfall run's motions, normalised, with their body as conditioning.

    Arguments:
        run_dir: the run's output folder (holding manifest.json).
        features: ``"humanml3d"``: HumanML3D's 263 values per row (``humanml3d/new_joint_vecs``,
            20 fps), normalised as ``(x - Mean) / Std`` with the ``Mean.npy``/``Std.npy`` the
            run wrote for its corpus; needs the ``humanml3d`` and ``npz`` artefacts.
            ``"positions"``: the npz's global joint positions (metres, Y up, the run's frame
            rate), ``J * 3`` values per frame, joint-major. The run writes no statistics of
            positions, so they are not normalised (``mean``/``std`` are None). ``J`` is the
            skeleton's: batch clips of one skeleton (``clips=``) or with batch_size 1.
        window, stride: window length and hop, in frames (rows for humanml3d).
        split: None (every item), or ``"train"``, ``"val"``, ``"test"``: the items the run's
            ``humanml3d/<split>.txt`` lists (the run's seeded split by source clip).
        pad: a clip shorter than ``window`` gives one zero-padded window (True) or none.
        seed: the seed of augmentation (the dataset is otherwise not random).
        augment: None, or a dict of ``footfall.sample_targets`` ranges (``{}`` for their
            defaults): every ``__getitem__`` re-reads the window's source clip, retargets it
            with the item's method onto a body drawn for (seed, epoch, index), and takes the
            window's features from that. Only for ``features="positions"``, and only for runs
            without ``normalise.resample_fps`` (the bindings read clips at their own rate).
        clips: None, or a function of a clip id returning whether to keep its items.

    Each sample is a dict: ``features`` (float32 [window, D]), ``mask`` (bool [window]),
    ``bone_lengths`` (float32 [J]: the norms of the target's rest offsets, in the npz's joint
    order), ``scale`` (float32 scalar, Eq. 1), ``clip_id``, ``target``, ``method`` (str),
    ``start`` (first frame of the window) and ``index``.

    Files are opened only inside ``__getitem__`` and closed before it returns, and the
    per-process cache of arrays is not pickled, so DataLoader workers share no file handle.
    """

    def __init__(self, run_dir, features="humanml3d", window=64, stride=None, split=None, pad=True, seed=0,
                 augment=None, clips=None, cache_items=64):
        if features not in FEATURES:
            raise ValueError(f"features: expected one of {', '.join(FEATURES)}, got {features!r}")
        if split is not None and split not in SPLITS:
            raise ValueError(f"split: expected None or one of {', '.join(SPLITS)}, got {split!r}")
        if int(window) < 1:
            raise ValueError(f"window: expected a frame count >= 1, got {window!r}")
        stride = window if stride is None else stride
        if int(stride) < 1:
            raise ValueError(f"stride: expected a frame count >= 1, got {stride!r}")
        if augment is not None and features != "positions":
            raise ValueError("augment: only with features='positions' (HumanML3D's 20 fps joints are not bound)")
        self.run_dir = pathlib.Path(run_dir)
        self.features = features
        self.window = int(window)
        self.stride = int(stride)
        self.split = split
        self.pad = bool(pad)
        self.seed = int(seed)
        self.augment = None if augment is None else dict(augment)
        self.epoch = 0
        self.cache_items = int(cache_items)
        manifest_path = self.run_dir / "manifest.json"
        with open(manifest_path, encoding="utf-8") as f:
            self.manifest = json.load(f)
        self.items = self._items(manifest_path, clips)
        if features == "humanml3d":
            self.mean, self.std = (np.load(self.run_dir / "humanml3d" / n, allow_pickle=False) for n in ("Mean.npy", "Std.npy"))
            if np.any(self.std <= 0):
                raise ValueError(f"{self.run_dir / 'humanml3d' / 'Std.npy'}: a standard deviation is not positive")
        else:
            self.mean = self.std = None
        # (item index, first frame) of every window, in item order.
        self.windows = []
        for i, item in enumerate(self.items):
            n = item["frames"]
            if n < self.window:
                if self.pad:
                    self.windows.append((i, 0))
                continue
            self.windows.extend((i, s) for s in range(0, n - self.window + 1, self.stride))
        self._cache = {}

    # The items: one per clip x target x method, in the manifest's clip order, then target
    # and method order (the order humanml3d/index.csv has).
    def _items(self, manifest_path, keep):
        npz = {}
        converted = []
        for clip in self.manifest["clips"]:
            if clip.get("status") not in ("converted", "skipped"):
                continue
            converted.append(clip)
            for out in clip.get("outputs", []):
                parts = out["path"].split("/")
                if parts[-1] == NPZ_NAME:
                    npz[(clip["id"], parts[-3], parts[-2])] = out["path"]
        if not npz:
            raise ValueError(f"{manifest_path}: the run wrote no {NPZ_NAME} (add npz to outputs.artefacts)")
        clips = {c["id"]: c for c in converted}
        hml = self.run_dir / "humanml3d"
        rows = None
        if self.features == "humanml3d" or self.split is not None:
            index = hml / "index.csv"
            if not index.exists():
                raise ValueError(f"{index}: missing (features='humanml3d' and split need the humanml3d artefact)")
            with open(index, newline="", encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
        wanted = None
        if self.split is not None:
            wanted = set((hml / f"{self.split}.txt").read_text(encoding="utf-8").split())
        listed = {out["path"] for c in converted for out in c.get("outputs", [])}
        items = []
        if rows is None:
            # npz holds the manifest's order: its clips, each clip's outputs in target and method order.
            rows = [{"id": None, "source_clip": k[0], "target": k[1], "method": k[2]} for k in npz]
        for row in rows:
            key = (row["source_clip"], row["target"], row["method"])
            if wanted is not None and row["id"] not in wanted:
                continue
            if keep is not None and not keep(key[0]):
                continue
            if key not in npz:
                raise ValueError(f"{manifest_path}: no {NPZ_NAME} for {'/'.join(key)} (conditioning needs the npz artefact)")
            item = {"clip_id": key[0], "target": key[1], "method": key[2], "npz": npz[key], "clip": clips[key[0]]}
            if self.features == "humanml3d":
                vecs = f"humanml3d/new_joint_vecs/{row['id']}.npy"
                if vecs not in listed:
                    raise ValueError(f"{manifest_path}: {vecs} of humanml3d/index.csv is not in the manifest")
                item["vecs"] = vecs
                item["frames"] = int(row["frames"]) - 1  # process_file gives one row fewer than frames
            else:
                item["frames"] = int(item["clip"]["frames"])
            items.append(item)
        return items

    def __len__(self):
        return len(self.windows)

    def set_epoch(self, epoch):
        """Draws new bodies for augmentation: window i's body depends on (seed, epoch, i)."""
        self.epoch = int(epoch)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_cache"] = {}  # every worker loads its own arrays
        return state

    def _load(self, i):
        """The item's arrays, loaded in this process (files closed at once), cached."""
        if i in self._cache:
            return self._cache[i]
        item = self.items[i]
        with np.load(self.run_dir / item["npz"], allow_pickle=False) as z:
            data = {"bone_lengths": _bone_lengths(z["offsets"]),
                    "scale": np.float32(z["scale"]), "fps": float(z["mocap_framerate"])}
            if self.features == "positions":
                p = z["positions"]
                data["features"] = p.reshape(p.shape[0], -1).astype(np.float32)
        if self.features == "humanml3d":
            data["features"] = np.load(self.run_dir / item["vecs"], allow_pickle=False)
        if data["features"].shape[0] != item["frames"]:
            raise ValueError(f"{self.run_dir / item['npz']}: {data['features'].shape[0]} frames, the run said {item['frames']}")
        if len(self._cache) >= self.cache_items:
            self._cache.pop(next(iter(self._cache)))
        self._cache[i] = data
        return data

    def source_clip(self, i):
        """The source clip of item i, read as the run read it (the manifest's settings)."""
        clip = self.items[i]["clip"]
        key = ("source", clip["id"])
        if key not in self._cache:
            kwargs = {"unit_m": clip["unit_m"], "up": clip["up_axis"].lower(),
                      "trim": clip["converter_frames_trimmed"]}
            if clip.get("frame_rate_source") == "override":
                kwargs["fps"] = clip["fps"]
            if clip.get("skeleton"):
                kwargs["skeleton"] = clip["skeleton"]["path"]
            path = pathlib.Path(clip["root"]) / clip["input"]
            source = footfall.read(str(path), **kwargs)
            if source.sha256 != clip["sha256"]:
                raise ValueError(f"{path}: changed since the run (its SHA-256 is not the manifest's)")
            if source.num_frames != int(clip["frames"]) or abs(source.fps - float(clip["fps"])) > 1e-9:
                raise ValueError(f"{path}: read at {source.fps} fps, {source.num_frames} frames; the run has "
                                 f"{clip['fps']} fps, {clip['frames']} frames (augment needs a run without "
                                 "normalise.resample_fps)")
            self._cache[key] = source
        return self._cache[key]

    def retargeted(self, i, target):
        """(features [frames, D], bone_lengths [J], scale) of item i's source clip retargeted
        onto target (anything footfall.retarget takes) with the item's method."""
        method, ground_match = _method_of(self.items[i]["method"])
        kwargs = {"ground_match": ground_match} if ground_match else {}
        result = footfall.retarget(self.source_clip(i), target, method=method, **kwargs)
        p = np.asarray(result.positions, dtype=np.float32)
        return p.reshape(p.shape[0], -1), _bone_lengths(result.offsets), np.float32(result.scale)

    def body(self, index):
        """The spec of the body window `index` is retargeted onto (augment), or None."""
        if self.augment is None:
            return None
        return footfall.sample_targets(1, _mix(self.seed, self.epoch, index), **self.augment)[0]

    def __getitem__(self, index):
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(f"window {index} of {len(self)}")
        i, start = self.windows[index]
        item = self.items[i]
        if self.augment is not None:
            features, lengths, scale = self.retargeted(i, self.body(index))
        else:
            data = self._load(i)
            features, lengths, scale = data["features"], data["bone_lengths"], data["scale"]
        rows = features[start:start + self.window]
        if self.mean is not None:
            rows = (rows - self.mean) / self.std
        out = np.zeros((self.window, rows.shape[1]), dtype=np.float32)
        out[:len(rows)] = rows
        mask = np.zeros(self.window, dtype=bool)
        mask[:len(rows)] = True
        return {"features": torch.from_numpy(out), "mask": torch.from_numpy(mask),
                "bone_lengths": torch.from_numpy(np.array(lengths, dtype=np.float32)),
                "scale": torch.tensor(scale, dtype=torch.float32), "clip_id": item["clip_id"],
                "target": item["target"], "method": item["method"], "start": start, "index": index}


def collate(samples):
    """DataLoader's default collation, except ``bone_lengths``, which is zero-padded to the
    batch's largest skeleton, with ``bone_mask`` (bool [batch, J]) True on real joints."""
    lengths = [s["bone_lengths"] for s in samples]
    j = max(len(x) for x in lengths)
    padded = torch.zeros(len(samples), j)
    bone_mask = torch.zeros(len(samples), j, dtype=torch.bool)
    for b, x in enumerate(lengths):
        padded[b, :len(x)] = x
        bone_mask[b, :len(x)] = True
    batch = torch.utils.data.default_collate([{k: v for k, v in s.items() if k != "bone_lengths"} for s in samples])
    batch["bone_lengths"] = padded
    batch["bone_mask"] = bone_mask
    return batch
