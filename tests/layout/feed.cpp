// SPDX-License-Identifier: MIT
// tests/layout/feed.cpp -- one translation unit of the layout link check (check_layout_link.cmake):
// defines a function that takes a detector, built with whatever layout macros the check passes.
#include <bdd/detector.hpp>
#include <bdd/fixed.hpp>

bdd::status feed(bdd::detector<3, 2, bdd::q16_16>& d) { return d.update(0, 1, bdd::q16_16::from_raw(1), 2); }
