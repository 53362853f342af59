"""footfall.run(): `footfall run` from Python, its manifest, its config and clip errors."""

import json
import shutil

import pytest

import footfall
from conftest import DATA, FIXTURES, WALK, cli

CONFIG = """\
version: 1
inputs:
  roots: [in]
retarget:
  targets:
    - preset: uniform-80
    - sample: {count: 2, seed: 5}
  methods: [limb-vector]
outputs:
  dir: out
  artefacts: [stats]
"""


@pytest.fixture
def library(tmp_path):
    (tmp_path / "in").mkdir()
    shutil.copy(WALK, tmp_path / "in")
    config = tmp_path / "run.yaml"
    config.write_text(CONFIG)
    return config


def test_run_returns_the_manifest(library, walk):
    manifest = footfall.run(library, threads=1)
    assert manifest == json.loads((library.parent / "out" / "manifest.json").read_text())
    assert manifest["counts"]["converted"] == 1 and manifest["counts"]["failed"] == 0
    # The config's sample target draws the bodies sample_targets() draws.
    specs = [t["spec"].split(": ", 1)[1] for t in manifest["targets"] if t["name"].startswith("sample")]
    assert specs == footfall.sample_targets(2, 5)
    # And the pipeline's statistics are measure()'s: the same record, the same schema; only
    # how the clip, input and target were named differs (a run names them by corpus id).
    # The default per-clip layout keeps every target x method's record in OUT/<id>/stats.json.
    records = json.loads((library.parent / "out" / "16_05" / "stats.json").read_text())["records"]
    stats = next(r for r in records if r["target"]["name"] == "uniform-80" and r["method"] == "limb-vector")
    stats["schema_version"] = footfall.measure(footfall.retarget(walk, "uniform-80"))["schema_version"]
    measured = footfall.measure(footfall.retarget(walk, "uniform-80"))
    for key in ("clip", "input", "target"):
        stats.pop(key), measured.pop(key)
    assert stats == measured


def test_overrides_replace_inputs_out_and_threads(library, tmp_path):
    manifest = footfall.run(library, input=[DATA / "cmu-bvh"], out=tmp_path / "elsewhere", threads=2)
    assert manifest["counts"]["converted"] == len(list((DATA / "cmu-bvh").glob("*.bvh")))
    assert (tmp_path / "elsewhere" / "manifest.json").is_file()
    assert not (tmp_path / "out").exists()


def test_a_bad_config_raises_as_the_cli_reports_it(tmp_path):
    config = tmp_path / "bad.yaml"
    config.write_text(CONFIG.replace("methods:", "metods:"))
    with pytest.raises(footfall.Error) as caught:
        footfall.run(config)
    e = caught.value
    assert (e.code, e.path, e.line) == ("config", str(config), 8)
    assert "retarget.metods" in e.message
    assert str(e) == cli("run", config, check=False).stderr.strip()
    assert not (tmp_path / "out").exists()


def test_a_missing_input_folder_is_a_config_error(library, tmp_path):
    with pytest.raises(footfall.Error) as caught:
        footfall.run(library, input=[tmp_path / "nowhere"])
    assert caught.value.code == "config" and "nowhere" in str(caught.value)


def test_failed_clips_raise_with_the_manifest(library):
    bad = FIXTURES / "bvh" / "bad" / "bad_number.bvh"
    shutil.copy(bad, library.parent / "in")
    with pytest.raises(footfall.RunError) as caught:
        footfall.run(library, threads=1)
    e = caught.value
    assert isinstance(e, footfall.Error)
    assert e.manifest["counts"]["converted"] == 1 and e.manifest["counts"]["failed"] == 1
    assert e.path.endswith("bad_number.bvh") and (e.line, e.code) == (12, "bad_number")
    assert len(e.failures) == 1 and e.failures[0] in str(e)
