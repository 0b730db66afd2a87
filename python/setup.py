"""Packages the extension the project's CMake build makes (build/python/gecco_bench).

The C++ is built by CMake, never by setuptools: one build of one library for the CLI and the module.
If the build folder ($GECCO_BUILD_DIR, default ../build) is not configured yet it is configured here
with the project's defaults; either way the module's target is built before it is copied.
"""
import os
import pathlib
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent


class BuildWithCMake(build_py):
    def run(self):
        build = pathlib.Path(os.environ.get("GECCO_BUILD_DIR", ROOT / "build")).resolve()
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "--build", str(build), "--target", "gecco_bench_python", "-j", jobs])
        super().run()
        built = build / "python" / "gecco_bench"
        dst = pathlib.Path(self.build_lib) / "gecco_bench"
        dst.mkdir(parents=True, exist_ok=True)
        for f in built.iterdir():
            if f.is_file():
                shutil.copy2(f, dst / f.name)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # a platform wheel: it carries the compiled _core
        return True


setup(
    packages=["gecco_bench"],
    package_data={"gecco_bench": ["*.pyi", "py.typed", "_core*.so"]},
    cmdclass={"build_py": BuildWithCMake},
    distclass=BinaryDistribution,
    zip_safe=False,
)
