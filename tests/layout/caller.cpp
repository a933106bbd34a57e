// SPDX-License-Identifier: MIT
// tests/layout/caller.cpp -- the other translation unit of the layout link check: calls feed() on a
// detector of its own layout. It links only when both units were built with the same layout.
#include <bdd/detector.hpp>
#include <bdd/fixed.hpp>

bdd::status feed(bdd::detector<3, 2, bdd::q16_16>& d);

int main() {
  bdd::detector<3, 2, bdd::q16_16> d;
  return feed(d) == bdd::status::not_configured ? 0 : 1;
}
