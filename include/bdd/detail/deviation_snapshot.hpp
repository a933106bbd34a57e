// SPDX-License-Identifier: MIT
// bdd/detail/deviation_snapshot.hpp -- a deviation detector's snapshot: its core's (one row of Cells
// cells, the references = the means, the row's offset 0), so the bytes, the fingerprint over the
// references and the bound, and the restore checks of a one-state tabular detector; a deviation epoch
// detector's likewise, its epoch detector's.
#ifndef BDD_DETAIL_DEVIATION_SNAPSHOT_HPP
#define BDD_DETAIL_DEVIATION_SNAPSHOT_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/detector_snapshot.hpp"
#include "bdd/detail/epoch_snapshot.hpp"
#include "bdd/deviation_detector.hpp"
#include "bdd/deviation_epoch_detector.hpp"
#include "bdd/snapshot_format.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

struct deviation_snapshot {
  template <std::size_t C, typename V, typename T>
  static std::uint32_t fingerprint(const deviation_detector<C, V, T>& d) noexcept {
    return detector_snapshot::fingerprint(d.core_);
  }
  template <std::size_t C, typename V, typename T>
  static snapshot_status save(const deviation_detector<C, V, T>& d, std::uint8_t* buffer,
                              std::size_t capacity) noexcept {
    return detector_snapshot::save(d.core_, buffer, capacity);
  }
  template <std::size_t C, typename V, typename T>
  static snapshot_status restore(deviation_detector<C, V, T>& d, const std::uint8_t* data, std::size_t size) noexcept {
    return detector_snapshot::restore(d.core_, data, size);
  }
  template <std::size_t C, typename V>
  static std::uint32_t fingerprint(const deviation_epoch_detector<C, V>& d) noexcept {
    return epoch_snapshot::fingerprint(d.engine_);
  }
  template <std::size_t C, typename V>
  static snapshot_status save(const deviation_epoch_detector<C, V>& d, std::uint8_t* buffer,
                              std::size_t capacity) noexcept {
    return epoch_snapshot::save(d.engine_, buffer, capacity);
  }
  template <std::size_t C, typename V>
  static snapshot_status restore(deviation_epoch_detector<C, V>& d, const std::uint8_t* data,
                                 std::size_t size) noexcept {
    return epoch_snapshot::restore(d.engine_, data, size);
  }
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_SNAPSHOT_HPP
