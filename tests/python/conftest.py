"""Shared fixtures of the Python package's tests (run by CTest: label python).

CTest sets PYTHONPATH to the build tree's package folder, FOOTFALL_SOURCE_DIR, FOOTFALL_EXE
(the CLI, for comparisons) and FOOTFALL_BINARY_DIR.
"""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

import footfall

SOURCE_DIR = pathlib.Path(os.environ.get("FOOTFALL_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE_DIR / "data"
FIXTURES = SOURCE_DIR / "tests" / "data"
# Every bundled clip: BVH from three converters and one CMU ASF/AMC pair.
CLIPS = sorted(DATA.glob("**/*.bvh")) + sorted(DATA.glob("**/*.amc"))
WALK = DATA / "cmu-bvh" / "16_05.bvh"


def run_two_clips(base, config_text, threads=2):
    """Runs config_text (inputs.roots: [in]) from base/run.yaml over two bundled clips copied
    into base/in, the walk (BVH) and 02_03.amc with its 02.asf; returns (config, manifest)."""
    (base / "in").mkdir()
    shutil.copy(WALK, base / "in")
    for name in ("02.asf", "02_03.amc"):
        shutil.copy(DATA / "cmu-asf-amc" / name, base / "in")
    config = base / "run.yaml"
    config.write_text(config_text)
    return config, footfall.run(config, threads=threads)


def binary_dir():
    """The build folder: FOOTFALL_BINARY_DIR, else the one holding the imported package."""
    if "FOOTFALL_BINARY_DIR" in os.environ:
        return pathlib.Path(os.environ["FOOTFALL_BINARY_DIR"])
    return pathlib.Path(footfall.__file__).resolve().parents[2]


def footfall_exe():
    return os.environ.get("FOOTFALL_EXE", str(binary_dir() / "tools" / "footfall"))


def cli(*args, check=True):
    """Runs the footfall CLI; returns the completed process (text output)."""
    return subprocess.run([footfall_exe(), *map(str, args)], capture_output=True, text=True, check=check)


@pytest.fixture(scope="session")
def clips():
    """Every bundled clip, read once: {path: Clip}."""
    return {path: footfall.read(path) for path in CLIPS}


@pytest.fixture(scope="session")
def walk(clips):
    return clips[WALK]


@pytest.fixture(scope="session")
def inspected():
    """`footfall inspect --json` of every bundled clip: {path: its object}."""
    out = json.loads(cli("inspect", "--json", *CLIPS).stdout)
    return {pathlib.Path(entry["file"]): entry for entry in out}
