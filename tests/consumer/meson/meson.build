# SPDX-License-Identifier: MIT
# A Meson project using bdd as a subproject (tests/consumer/meson.cmake places bdd in subprojects/).
project('bdd_meson_consumer', 'cpp', default_options : ['cpp_std=c++17'])
bdd_dep = subproject('bdd').get_variable('bdd_dep')
executable('consumer', 'main.cpp', dependencies : bdd_dep)
