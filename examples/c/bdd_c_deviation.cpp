// SPDX-License-Identifier: MIT
// The C++ side of the C interface's deviation families: the one C++ file of a C program that includes
// bdd/c_deviation_api.hpp, which defines every bdd_dev_* function bdd.h declares.
#include <bdd/c_deviation_api.hpp>
