"""The fused engine's C++ kernels, built at install where a compiler is found.

``optional=True``: without a compiler the install goes on, and the engine runs its
numba kernels instead (``inference/native.py`` says so in one line).
"""
from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class BuildExt(build_ext):
    # no FMA contraction and no fast-math: the pass must agree with the numba and
    # torch paths to rounding on every platform
    FLAGS = {"msvc": ["/O2", "/fp:precise", "/std:c++17"],
             "unix": ["-O2", "-std=c++17", "-ffp-contract=off", "-fno-fast-math"]}

    def build_extensions(self):
        flags = self.FLAGS.get(self.compiler.compiler_type, self.FLAGS["unix"])
        for ext in self.extensions:
            ext.extra_compile_args = flags
        super().build_extensions()


setup(
    ext_modules=[Extension("dedp_sumo.inference._fused_native", ["dedp_sumo/inference/fused_native.cpp"],
                           language="c++", optional=True)],
    cmdclass={"build_ext": BuildExt},
)
