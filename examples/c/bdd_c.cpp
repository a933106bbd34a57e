// SPDX-License-Identifier: MIT
// The C++ side of the C interface: the one C++ file of a C program that includes bdd/c_api.hpp, which
// defines every function bdd.h declares.
#include <bdd/c_api.hpp>
