// SPDX-License-Identifier: MIT
#include "bdd/sim/replay_shapes.hpp"

namespace bdd::sim::replay_detail {
shape_fn find_sequential_shape(std::size_t states, std::size_t actions) {
  return find_shape<bdd::sequential_threshold>(states, actions);
}
}  // namespace bdd::sim::replay_detail
