// SPDX-License-Identifier: MIT
// Compiled with -ffreestanding -fno-exceptions -fno-rtti; its object's symbol table is checked
// (tests/check_symbols.cmake) for any reference to the heap, exceptions or RTTI.
#include <bdd/bdd.hpp>

template class bdd::detector<11, 3, bdd::q16_16>;
template class bdd::detector<11, 3, float>;
template class bdd::sample_distribution<11, 3>;

// Instantiate the configuration from double too: firmware may build from host-exported tables.
bdd::detector<11, 3, bdd::q16_16> q16_from_double(const double (&q)[11][3]) {
  return bdd::detector<11, 3, bdd::q16_16>::from_double(q, 0.4, 0.3);
}
