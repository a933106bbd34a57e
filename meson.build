# SPDX-License-Identifier: MIT
# bdd for Meson projects, as a subproject:
#   bdd_dep = subproject('bdd').get_variable('bdd_dep')       the header-only C++17 library
#   bdd_c_dep = subproject('bdd').get_variable('bdd_c_dep')   the C interface (bdd.h), for C code
# The version is the release's (tests/check_packaging.cmake keeps it equal to CMakeLists.txt's).
project('bdd', 'cpp', version : '0.4.0', license : 'MIT', meson_version : '>=0.56.0',
        default_options : ['cpp_std=c++17'])

bdd_inc = include_directories('include')
bdd_dep = declare_dependency(include_directories : bdd_inc, version : meson.project_version())

# The C++ side of bdd.h compiled once with the consumer's toolchain: freestanding, no exceptions, no
# RTTI, so the archive needs no C++ runtime at run time.
bdd_c_lib = static_library('bdd_c', 'examples/c/bdd_c.cpp', 'examples/c/bdd_c_deviation.cpp',
                           include_directories : bdd_inc,
                           cpp_args : ['-fno-exceptions', '-fno-rtti', '-ffreestanding'])
bdd_c_dep = declare_dependency(include_directories : bdd_inc, link_with : bdd_c_lib,
                               version : meson.project_version())

meson.override_dependency('bdd', bdd_dep)
