// SPDX-License-Identifier: MIT
// The C++ side of the C example: one definition per detector type the C code declared.
#include "monitors.h"

#include <bdd/c_api.hpp>

BDD_C_DEFINE(readme_monitor, 3, 2, bdd::q16_16, bdd::paper_threshold);
BDD_C_DEFINE(sequential_monitor, 3, 2, float, bdd::sequential_threshold);
