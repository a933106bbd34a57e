# SPDX-License-Identifier: MIT
# A Conan 2 recipe for the header-only library, from this source tree:
#   conan create .            (then require "bdd/0.4.0"; CMakeDeps gives bdd::bdd)
# The C interface's two C++ files are packaged with the headers (share/bdd/c): a C project compiles
# them with its own toolchain, as with find_package.
from conan import ConanFile
from conan.tools.files import copy
import os


class BddConan(ConanFile):
    name = "bdd"
    version = "0.4.0"
    license = "MIT"
    description = ("Bellman Deviation Detection: a freestanding, allocation-free monitor for "
                   "reinforcement-learning controllers (C++17, header-only, with a C99 interface)")
    topics = ("reinforcement-learning", "security", "embedded", "fixed-point")
    package_type = "header-library"
    exports_sources = "include/*", "examples/c/bdd_c.cpp", "examples/c/bdd_c_deviation.cpp", "LICENSE"
    no_copy_source = True

    def package_id(self):
        self.info.clear()

    def package(self):
        copy(self, "*", src=os.path.join(self.source_folder, "include"),
             dst=os.path.join(self.package_folder, "include"))
        copy(self, "bdd_c*.cpp", src=os.path.join(self.source_folder, "examples", "c"),
             dst=os.path.join(self.package_folder, "share", "bdd", "c"))
        copy(self, "LICENSE", src=self.source_folder, dst=os.path.join(self.package_folder, "licenses"))

    def package_info(self):
        self.cpp_info.bindirs = []
        self.cpp_info.libdirs = []
        self.cpp_info.set_property("cmake_file_name", "bdd")
        self.cpp_info.set_property("cmake_target_name", "bdd::bdd")
        self.cpp_info.set_property("pkg_config_name", "bdd")
