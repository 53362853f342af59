"""The package itself: its version, and `cmake --install` putting an importable copy in place."""

import os
import re
import subprocess
import sys

import footfall
from conftest import SOURCE_DIR, WALK, binary_dir


def test_version_is_the_cmake_project_version():
    project = re.search(r"project\(footfall VERSION (\S+)", (SOURCE_DIR / "CMakeLists.txt").read_text())
    assert footfall.__version__ == project.group(1)


def test_cmake_install_gives_an_importable_package(tmp_path):
    subprocess.run(["cmake", "--install", str(binary_dir()), "--prefix", str(tmp_path)], check=True,
                   capture_output=True)
    site = tmp_path / "lib" / "python3" / "dist-packages"
    assert (site / "footfall" / "__init__.py").is_file()
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run(
        [sys.executable, "-c", f"import footfall; print(footfall.__file__, footfall.read({str(WALK)!r}).num_frames)"],
        env=env, capture_output=True, text=True, check=True).stdout.split()
    assert out[0].startswith(str(site)) and out[1] == "295"
