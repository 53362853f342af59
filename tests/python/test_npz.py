"""The npz artefact (docs/python.md, "The npz artefact"), read by numpy itself.

A run writes motion.npz and the motion tensor for two clips x two targets; every field of
every archive is checked against what else says the same thing: the tensor (read with
OpenImageIO, not Footfall), the bindings' retarget() of the same clip (core), the manifest,
and numpy's own forward kinematics of the archive's rotations and translations.
"""

import json

import numpy as np
import pytest

import footfall
from conftest import run_two_clips

CONFIG = """\
version: 1
inputs:
  roots: [in]
retarget:
  targets:
    - preset: paper-table1
    - name: long-shin
      segments: {thigh: 0.85, shin: {length_m: 0.48}}
  methods: [copy, limb-vector]
outputs:
  dir: out
  layout: per-item
  artefacts: [tensor, npz]
"""

FIELDS = {"mocap_framerate", "joint_names", "parents", "offsets", "rotations", "translations", "positions",
          "contacts", "contact_names", "scale", "target", "target_name", "method", "clip_id", "source",
          "source_sha256", "footfall_version"}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    base = tmp_path_factory.mktemp("npz")
    config, manifest = run_two_clips(base, CONFIG)
    return base, config, manifest


def items(manifest):
    for clip in manifest["clips"]:
        for out in clip["outputs"]:
            if out["path"].endswith("motion.npz"):
                yield clip, out["path"]


def quat_mul(a, b):
    """Hamilton product of (..., 4) xyzw quaternions."""
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz], -1)


def quat_apply(q, v):
    u, w = q[..., :3], q[..., 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def numpy_fk(parents, rotations, translations):
    rot = rotations.astype(np.float64)
    trans = translations.astype(np.float64)
    glob_r, glob_p = np.empty_like(rot), np.empty_like(trans)
    for j, p in enumerate(parents):
        if p < 0:
            glob_r[:, j], glob_p[:, j] = rot[:, j], trans[:, j]
        else:
            glob_r[:, j] = quat_mul(glob_r[:, p], rot[:, j])
            glob_p[:, j] = glob_p[:, p] + quat_apply(glob_r[:, p], trans[:, j])
    return glob_p


def test_every_item_has_an_archive_numpy_reads_without_pickle(run):
    base, _, manifest = run
    found = list(items(manifest))
    assert manifest["counts"]["converted"] == 2 and len(found) == 2 * 2 * 2
    for _, path in found:
        with np.load(base / "out" / path, allow_pickle=False) as z:
            assert set(z.files) == FIELDS, path
            assert z["rotations"].dtype == np.float32 and z["positions"].dtype == np.float32
            assert z["parents"].dtype == np.int32 and z["contacts"].dtype == np.bool_
            assert z["mocap_framerate"].shape == () and z["scale"].shape == ()
            assert list(z["contact_names"]) == ["left_heel", "left_toe", "right_heel", "right_toe"]


def test_fields_match_the_core_result_the_manifest_and_numpy_fk(run):
    base, _, manifest = run
    sources = {clip["id"]: clip for clip in manifest["clips"]}
    specs = {t["name"]: t["spec"] for t in manifest["targets"]}
    for clip, path in items(manifest):
        z = np.load(base / "out" / path, allow_pickle=False)
        kwargs = {"skeleton": str(base / "in" / "02.asf")} if clip["input"].endswith(".amc") else {}
        source = footfall.read(str(base / "in" / clip["input"]), **kwargs)
        target, method = path.split("/")[-3:-1]
        # A preset's spec as the manifest names it, "preset <name>: <spec>"; retarget() takes the spec.
        # A method folder is the method, with its ground match for limb-vector ("limb-vector-robust").
        name = next(m for m in footfall.METHODS if method == m or method.startswith(m + "-"))
        result = footfall.retarget(source, specs[target].split(": ")[-1], method=name)
        assert str(z["clip_id"]) == clip["id"] and str(z["source"]) == clip["input"]
        assert str(z["source_sha256"]) == sources[clip["id"]]["sha256"] == source.sha256
        assert str(z["target_name"]) == target and str(z["method"]) == method
        assert str(z["target"]) == specs[target]
        assert str(z["footfall_version"]) == footfall.__version__
        assert float(z["mocap_framerate"]) == pytest.approx(result.fps, rel=1e-12)
        assert float(z["scale"]) == pytest.approx(result.scale, rel=1e-12)
        assert list(z["joint_names"]) == list(result.joint_names)
        assert np.array_equal(z["parents"], np.asarray(result.parents))
        np.testing.assert_allclose(z["offsets"], np.asarray(result.offsets), atol=1e-6)
        for field in ("rotations", "translations", "positions"):
            np.testing.assert_allclose(z[field], getattr(result, field), atol=1e-6, err_msg=f"{path} {field}")
        # Local rotations (x, y, z, w) and translations give back the global positions.
        np.testing.assert_allclose(numpy_fk(z["parents"], z["rotations"], z["translations"]), z["positions"],
                                   atol=2e-5, err_msg=path)
        assert z["contacts"].shape == (len(z["positions"]), 4)


def tensor_of(path):
    oiio = pytest.importorskip("OpenImageIO")
    parts = {}
    index = 0
    while True:
        buf = oiio.ImageBuf(str(path), index, 0)
        if buf.has_error:
            break
        spec = buf.spec()
        parts[spec.getattribute("oiio:subimagename")] = (spec, buf.get_pixels(oiio.FLOAT))
        index += 1
        if index >= buf.nsubimages:
            break
    return parts


def test_positions_and_contacts_equal_the_motion_tensor(run):
    base, _, manifest = run
    for _, path in items(manifest):
        z = np.load(base / "out" / path, allow_pickle=False)
        parts = tensor_of(base / "out" / path.replace("motion.npz", "motion.exr"))
        spec, joints = parts["joints"]
        assert list(spec.getattribute("footfall:jointNames")) == list(z["joint_names"])
        assert spec.getattribute("footfall:layout") == "time-rows"
        pos = np.stack([joints[:, :, spec.channelindex(c)] for c in ("pos.x", "pos.y", "pos.z")], -1)  # joint x frame
        assert np.array_equal(pos.transpose(1, 0, 2), z["positions"]), path
        fspec, frames = parts["frames"]
        channel = {name: frames[0, :, i] for i, name in enumerate(fspec.channelnames)}
        contacts = z["contacts"]
        # The tensor's per-foot contact is "any point of the foot": heel or toe.
        assert np.array_equal(channel["contact.left"] > 0.5, contacts[:, 0] | contacts[:, 1]), path
        assert np.array_equal(channel["contact.right"] > 0.5, contacts[:, 2] | contacts[:, 3]), path
        assert contacts.any(), path  # a walk and a run plant their feet


def test_archives_are_byte_identical_at_any_thread_count(run, tmp_path):
    base, config, manifest = run
    footfall.run(config, out=tmp_path / "one", threads=1)
    for _, path in items(manifest):
        assert (tmp_path / "one" / path).read_bytes() == (base / "out" / path).read_bytes(), path
    assert json.loads((tmp_path / "one" / "manifest.json").read_text())["clips"] == manifest["clips"]


def test_contacts_are_the_sources_heel_and_toe_points_by_footfalls_rule(run):
    # Footfall's rule (core/contacts.h): a point in contact is within contact_height_m
    # (0.05 m) of its resting height, the 5th percentile of its height over the clip.
    base, _, manifest = run
    for clip, path in items(manifest):
        kwargs = {"skeleton": str(base / "in" / "02.asf")} if clip["input"].endswith(".amc") else {}
        source = footfall.read(str(base / "in" / clip["input"]), **kwargs)
        contacts = np.load(base / "out" / path, allow_pickle=False)["contacts"]
        assert len(contacts) == source.num_frames
        for side, (heel, toe) in (("left", (0, 1)), ("right", (2, 3))):
            leg = source.legs[side]
            height = {k: source.positions[:, leg[k], 1] for k in ("ankle", "toe", "toe_tip") if leg[k] is not None}
            above = {k: h - np.percentile(h, 5) for k, h in height.items()}
            assert (above["ankle"][contacts[:, heel]] <= 0.05 + 1e-9).all(), path
            toe_above = np.minimum(*(above[k] for k in ("toe", "toe_tip") if k in above)) if len(above) > 2 else above["toe_tip"]
            assert (toe_above[contacts[:, toe]] <= 0.05 + 1e-9).all(), path
            # Heel and toe are separate columns: a walk rolls from heel to toe.
            assert (contacts[:, heel] != contacts[:, toe]).any(), path
