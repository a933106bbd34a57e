// SPDX-License-Identifier: MIT
// Must not compile: a run-time shape has no snapshot size until init() gives it one, so the constant
// snapshot_size<Monitor>() refuses it (snapshot_size(monitor) is its size), instead of the size of a
// table of dynamic_extent cells.
#include "bdd/snapshot.hpp"

constexpr std::size_t bytes = bdd::snapshot_size<bdd::dynamic_detector<float>>();
