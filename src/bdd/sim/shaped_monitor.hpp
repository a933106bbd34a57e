// SPDX-License-Identifier: MIT
// bdd/sim/shaped_monitor.hpp -- the library's detectors for a table shape known only at run time.
//
// A Q-table read from a file (replay) or an MDP read from a file (the simulation) has its shape at
// run time: a monitor made here is the library's run-time-shaped detector (bdd::dynamic_detector, or
// bdd::dynamic_epoch_detector) on storage the monitor owns, reached through one virtual call per
// method. It gives the verdicts, alarms and snapshot bytes of bdd::detector<S, A, ...> of the same
// shape (tests/dynamic_extents.cpp). Shapes: 1 to max_monitor_states states, 1 to
// max_monitor_actions actions (their product within the library's max_dynamic_cells).
#ifndef BDD_SIM_SHAPED_MONITOR_HPP
#define BDD_SIM_SHAPED_MONITOR_HPP

#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bdd/sim/detection_mode.hpp"
#include "bdd/sim/io.hpp"

namespace bdd::sim {

/// The largest shapes a monitor takes: up to 2^24 states and 2^8 actions, their product within the
/// library's 2^24 cells (bdd::max_dynamic_cells) -- a simulated MDP's shape (mdp_file.hpp's limits).
inline constexpr std::size_t max_monitor_states = std::size_t{1} << 24, max_monitor_actions = 256;
static_assert(max_q_table_states <= max_monitor_states && max_q_table_actions == max_monitor_actions,
              "a monitor takes every Q-table the reader takes");

/// Whether a detector type is an epoch_detector (configured with a window, not min_samples).
template <typename Detector>
constexpr bool is_epoch_detector = false;
template <std::size_t S, std::size_t A, typename V>
constexpr bool is_epoch_detector<bdd::epoch_detector<S, A, V>> = true;

template <typename Value>
class shaped_monitor {
 public:
  virtual ~shaped_monitor() = default;
  virtual std::size_t states() const = 0;
  virtual std::size_t actions() const = 0;
  /// configure_from_double with q_hat row-major (x * actions + u). `samples` is min_samples (paper,
  /// sequential) or the window W (epoch); `options` are read by sequential and epoch only.
  virtual bdd::status configure(const double* q_hat, double gamma, double epsilon_bar, std::uint64_t samples,
                                const bdd::sequential_options& options) = 0;
  virtual bdd::status update(std::size_t x, std::size_t u, Value r, std::size_t x_next) = 0;
  virtual bdd::verdict<Value> check() const = 0;
  virtual bool breached() const = 0;
  /// The latched alarm (the epoch detector's, without its window and bank).
  virtual bdd::alarm_record<Value> alarm() const = 0;
  virtual Value mean(std::size_t x, std::size_t u) const = 0;
  virtual std::uint32_t visits(std::size_t x, std::size_t u) const = 0;
  virtual std::uint32_t rejections(bdd::status reason) const = 0;
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual bdd::snapshot_status restore(const std::uint8_t* data, std::size_t size) = 0;
};

/// A fresh, unconfigured monitor of that shape, or nullptr when shape_supported() refuses it.
template <typename Value>
std::unique_ptr<shaped_monitor<Value>> make_shaped_monitor(detection_mode mode, std::size_t states,
                                                           std::size_t actions);
bool shape_supported(std::size_t states, std::size_t actions);
/// The supported shapes, in words, for messages and --help.
std::string supported_shapes();

}  // namespace bdd::sim

#endif  // BDD_SIM_SHAPED_MONITOR_HPP
