/* SPDX-License-Identifier: MIT */
/* bdd/version.h -- the release's version, one definition for C (bdd.h) and C++ (config.hpp): a
 * translation unit that includes both sees the same macros once. CMakeLists.txt checks the string
 * against the project's version. */
#ifndef BDD_VERSION_H
#define BDD_VERSION_H

#define BDD_VERSION_MAJOR 0
#define BDD_VERSION_MINOR 4
#define BDD_VERSION_PATCH 0
#define BDD_VERSION_STRING "0.4.0"

#endif /* BDD_VERSION_H */
