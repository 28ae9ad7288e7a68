#!/usr/bin/python3
# `pip install --no-build-isolation .` from the checkout: builds the Python
# module with the project's own CMake build (Debian's pybind11-dev and numpy;
# no network) and installs it as the package `pltrack`. Use a venv made with
# `python3 -m venv --system-site-packages` so that numpy is found.
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(HERE, "CMakeLists.txt")) as f:
        for line in f:
            if line.startswith("project(pltrack VERSION"):
                return line.split("VERSION")[1].split()[0]
    raise RuntimeError("no version in CMakeLists.txt")


class CMakeBuild(build_ext):
    """The extension is the CMake target pltrack_python (python/CMakeLists.txt)."""

    def build_extension(self, ext):
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        jobs = os.environ.get("PLTRACK_PIP_JOBS", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                               "-DPLTRACK_BUILD_TESTS=OFF", "-DPLTRACK_BUILD_BENCH=OFF",
                               "-DPython_EXECUTABLE=" + sys.executable])
        subprocess.check_call(["cmake", "--build", build, "-j", jobs, "--target", "pltrack_python"])
        package = os.path.join(build, "python", "pltrack")
        built = [f for f in os.listdir(package) if f.startswith("_pltrack") and f.endswith(".so")]
        if len(built) != 1:
            raise RuntimeError("expected one module in " + package + ", found " + str(built))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(package, built[0]), target)
        # The HDF5 reader's helper process (io/hdf5_isolated.cpp), beside the
        # module, where the module looks for it; built where libhdf5 is.
        helper = os.path.join(build, "libexec", "pltrack", "pltrack-hdf5-reader")
        if os.path.exists(helper):
            shutil.copy2(helper, os.path.join(os.path.dirname(target), "pltrack-hdf5-reader"))


setup(
    name="pltrack",
    version=project_version(),
    description="Line (power line) tracking in event-camera streams",
    packages=["pltrack"],
    package_dir={"pltrack": "python/pltrack"},
    ext_modules=[Extension("pltrack._pltrack", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
