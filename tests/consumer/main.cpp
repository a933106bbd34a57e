// SPDX-License-Identifier: MIT
#include <bdd/bdd.hpp>
#include <cstdio>

int main() {
  const double q[2][2] = {{1.0, 2.0}, {3.0, 0.5}};
  auto d = bdd::detector<2, 2, bdd::q16_16>::from_double(q, 0.5, 0.25);
  if (d.update(0, 0, bdd::q16_16(0.5), 1) != bdd::status::ok) return 1;
  const auto v = d.check();
  std::printf("breach=%d x=%zu u=%zu\n", v.breach ? 1 : 0, v.x, v.u);
  return d.configuration() == bdd::status::ok ? 0 : 1;
}
