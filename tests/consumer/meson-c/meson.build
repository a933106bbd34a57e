# SPDX-License-Identifier: MIT
# A Meson project in C using bdd's C interface as a subproject (tests/consumer/meson.cmake places bdd
# in subprojects/).
project('bdd_meson_c_consumer', 'c', default_options : ['c_std=c99'])
bdd_c_dep = subproject('bdd').get_variable('bdd_c_dep')
executable('c_consumer', 'main.c', dependencies : bdd_c_dep)
