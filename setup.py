# SPDX-License-Identifier: Apache-2.0
"""pip/setuptools front end of the Python bindings: build_ext configures polyvol with CMake (the
library and the python_bindings target only: no tests, benchmarks, tools or Vulkan) and builds
the extension polyvol._polyvol; the pure-Python package comes from python_bindings/polyvol.

    pip install --no-build-isolation .                      # offline, the system's setuptools
    POLYVOL_CMAKE_ARGS="-DPOLYVOL_FIT=OFF" pip install ...  # extra CMake arguments (here: no Ceres)

Environment: POLYVOL_CMAKE_ARGS (extra configure arguments, split like a shell does),
POLYVOL_PIP_BUILD_DIR (a directory for every build product: the CMake tree in cmake/, setuptools'
own in setuptools/ and the egg-info; kept, so a second install rebuilds only what changed; default:
setuptools' build/ and the checkout), CMAKE_BUILD_PARALLEL_LEVEL.
"""
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
BUILD_DIR = os.environ.get("POLYVOL_PIP_BUILD_DIR")
OPTIONS = {}
if BUILD_DIR:
    BUILD_DIR = pathlib.Path(BUILD_DIR).resolve()
    BUILD_DIR.mkdir(parents=True, exist_ok=True)
    OPTIONS = {"build": {"build_base": str(BUILD_DIR / "setuptools")}, "egg_info": {"egg_base": str(BUILD_DIR)}}


def cmake_project_version():
    """The VERSION of project(polyvol ...) in CMakeLists.txt: the one home of the version."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    match = re.search(r"project\(\s*polyvol\s+VERSION\s+([0-9]+(?:\.[0-9]+)*)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt: no 'project(polyvol VERSION x.y.z' found")
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = (BUILD_DIR or pathlib.Path(self.build_temp).resolve()) / "cmake"
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            "-DCMAKE_BUILD_TYPE=Release", f"-DPython_EXECUTABLE={sys.executable}",
            "-DPOLYVOL_PYTHON=ON", "-DPOLYVOL_TESTS=OFF", "-DPOLYVOL_BENCH=OFF", "-DPOLYVOL_TOOLS=OFF",
            "-DPOLYVOL_VULKAN=OFF", "-DPOLYVOL_FUZZ=OFF", "-DBUILD_SHARED_LIBS=OFF",
        ] + shlex.split(os.environ.get("POLYVOL_CMAKE_ARGS", ""))
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build_dir), "-j", jobs,
                        "--target", "polyvol_python", "polyvol_python_files"], check=True)
        built = sorted((build_dir / "python" / "polyvol").glob("_polyvol*" + (
            ".pyd" if os.name == "nt" else ".so")))
        if not built:
            raise RuntimeError(f"{build_dir}/python/polyvol: the CMake build made no _polyvol module")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    version=cmake_project_version(),
    packages=["polyvol"],
    package_dir={"polyvol": "python_bindings/polyvol"},
    ext_modules=[Extension("polyvol._polyvol", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
    options=OPTIONS,
)
