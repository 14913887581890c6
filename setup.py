"""pip install --no-build-isolation . : the Python module through the project's CMake.

The setuptools backend (pyproject.toml) drives the same CMake build as
`cmake --preset release`, configured for the interpreter that installs
(-DPython3_EXECUTABLE=sys.executable), with tests and benchmarks off, and
builds only the module target (coscad_python). The wheel holds the package
coscad/: every file of python/coscad/ (the Python code, stubs, markers),
the _coscad extension, and the data the module reads at run time as
coscad/data (data/ and reports/make_figures.py, laid out as the CMake
install lays out share/coscad; engine/resources.h finds it beside the
extension).

The build folder is build-pip-<interpreter tag> (build-pip-cpython-311) in
the source tree: kept, so a second install rebuilds only what changed, and
beside build/ rather than inside it because ccache (CCACHE_BASEDIR) matches
compilations by paths relative to the build folder, so a folder at build/'s
depth reuses the objects of `cmake --preset release` (a first install then
takes about 2 minutes of a loaded 2-core machine instead of 12). setuptools'
own scratch goes in the same folder.

The environment is honoured: CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache;
CCACHE_BASEDIR and the other CCACHE_* variables pass through),
CMAKE_BUILD_PARALLEL_LEVEL (default 2), COSCAD_PIP_BUILD_DIR (another build
folder) and COSCAD_CMAKE_ARGS (more -D options, split as a shell would, e.g.
"-DCOSCAD_ISA=baseline").
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
PACKAGE_SOURCE = ROOT / "python" / "coscad"
# The build folder, per interpreter ABI (e.g. cpython-311), relative to ROOT.
SCRATCH = f"build-pip-{sys.implementation.cache_tag}"
# Files of python/coscad/ that build the package rather than belong to it.
BUILD_FILES = {"CMakeLists.txt", "__pycache__"}


def refuse_python_without_numpy():
    """The module returns NumPy arrays: without NumPy it would import and fail on its first call."""
    try:
        import numpy  # noqa: F401
    except ImportError as e:
        sys.exit(f"coscad: building the Python module needs NumPy for {sys.executable} "
                 f"(it returns NumPy arrays), and that interpreter cannot import numpy ({e}): "
                 "apt install python3-numpy, and install with /usr/bin/python3 or in a virtual environment "
                 "made with /usr/bin/python3 -m venv --system-site-packages")


def project_version():
    """project(coscad VERSION x.y.z) in CMakeLists.txt: the version is set in that one place."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"project\(\s*coscad\s+VERSION\s+([0-9][0-9.]*)", text)
    if not m:
        sys.exit(f"coscad: no project(coscad VERSION x.y.z) in {ROOT / 'CMakeLists.txt'}")
    return m.group(1)


def copy_tree(src, dst):
    """Copies src into dst (replacing what was there), leaving out build files and bytecode."""
    if dst.exists():
        shutil.rmtree(dst)
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns(*BUILD_FILES, "*.pyc"))


class BuildPackage(build_py):
    """The package's files: all of python/coscad/ and the run-time data as coscad/data."""

    def run(self):
        # The build folder is kept: start the package afresh, so that a file
        # gone from the sources is gone from the wheel.
        package = Path(self.build_lib) / "coscad"
        if package.exists():
            shutil.rmtree(package)
        super().run()
        package.mkdir(parents=True, exist_ok=True)
        for entry in sorted(PACKAGE_SOURCE.iterdir()):
            if entry.name in BUILD_FILES or entry.suffix == ".pyc":
                continue
            if entry.is_dir():
                copy_tree(entry, package / entry.name)
            else:
                shutil.copy2(entry, package / entry.name)
        copy_tree(ROOT / "data", package / "data")
        (package / "data" / "reports").mkdir(exist_ok=True)
        shutil.copy2(ROOT / "reports" / "make_figures.py", package / "data" / "reports" / "make_figures.py")
        shutil.copy2(ROOT / "reports" / "tornado_charts.py", package / "data" / "reports" / "tornado_charts.py")


class CMakeModule(build_ext):
    """Builds the _coscad extension with the project's CMake and copies it where setuptools expects it."""

    def build_extension(self, ext):
        cmake = shutil.which("cmake")
        if not cmake:
            sys.exit("coscad: building the Python module needs CMake 3.25 or newer: apt install cmake")
        build_dir = Path(os.environ.get("COSCAD_PIP_BUILD_DIR") or ROOT / SCRATCH)
        args = [cmake, "-S", str(ROOT), "-B", str(build_dir),
                "-DCMAKE_BUILD_TYPE=Release",
                f"-DPython3_EXECUTABLE={sys.executable}",
                "-DCOSCAD_BUILD_PYTHON=ON", "-DCOSCAD_PYTHON_REQUIRED=ON",
                "-DCOSCAD_BUILD_TESTS=OFF", "-DCOSCAD_BUILD_BENCHMARKS=OFF"]
        if not (build_dir / "CMakeCache.txt").exists() and shutil.which("ninja"):
            args += ["-G", "Ninja"]  # the generator is fixed when the folder is first configured
        launcher = os.environ.get("CMAKE_CXX_COMPILER_LAUNCHER")
        if launcher:
            args.append(f"-DCMAKE_CXX_COMPILER_LAUNCHER={launcher}")
        try:
            import pybind11
            pybind11_dir = Path(pybind11.get_cmake_dir())
            if (pybind11_dir / "pybind11Config.cmake").exists():
                args.append(f"-Dpybind11_DIR={pybind11_dir}")
        except (ImportError, AttributeError, OSError):
            pass  # CMake looks in its own places (Debian's pybind11-dev: /usr/lib/cmake/pybind11)
        args += shlex.split(os.environ.get("COSCAD_CMAKE_ARGS", ""))
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or "2"
        print(f"coscad: configuring {build_dir} for {sys.executable}", flush=True)
        subprocess.run(args, check=True)
        subprocess.run([cmake, "--build", str(build_dir), "--target", "coscad_python", "-j", jobs], check=True)

        built = build_dir / "python" / "coscad" / ("_coscad" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.exists():
            found = sorted(p.name for p in built.parent.glob("_coscad*")) if built.parent.exists() else []
            sys.exit(f"coscad: the build made no {built} (found: {', '.join(found) or 'nothing'})")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


refuse_python_without_numpy()
(ROOT / SCRATCH).mkdir(exist_ok=True)  # egg_base must exist
setup(
    version=project_version(),
    packages=["coscad"],
    package_dir={"": "python"},
    zip_safe=False,
    ext_modules=[Extension("coscad._coscad", sources=[])],
    cmdclass={"build_py": BuildPackage, "build_ext": CMakeModule},
    # setuptools' scratch in the build folder, not python/coscad.egg-info or
    # build/lib.* among the CMake preset's files (relative: setuptools runs
    # in the source folder).
    options={"build": {"build_base": f"{SCRATCH}/setuptools"},
             "egg_info": {"egg_base": SCRATCH}},
)
