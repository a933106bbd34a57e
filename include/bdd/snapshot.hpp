// SPDX-License-Identifier: MIT
// bdd/snapshot.hpp -- a monitor's accumulated evidence, saved to bytes and restored after a reset.
//
//   std::uint8_t buffer[bdd::snapshot_size<decltype(d)>()];
//   bdd::save_snapshot(d, buffer, sizeof buffer);       // e.g. to a RAM region that survives a reset
//   ... reset: configure d exactly as before, then
//   bdd::restore_snapshot(d, buffer, sizeof buffer);    // ok: d continues as if never interrupted
//
// A snapshot holds the state that changes with the samples (every cell's D and T, t_c, the alarm,
// the refusal counts; the epoch detector's second bank and window position), not the configuration:
// firmware keeps Q-hat in flash and configures at boot as always, and restore checks that the
// configuration it restores into is the one the snapshot was taken under (a CRC-32 fingerprint of
// Q-hat, gamma * V-hat, xi, min_samples, the sequential options and the epoch length).
//
// The bytes: bdd/snapshot_format.hpp. A detector's: bdd/detail/detector_snapshot.hpp; an epoch
// detector's: bdd/detail/epoch_snapshot.hpp.
#ifndef BDD_SNAPSHOT_HPP
#define BDD_SNAPSHOT_HPP

#include <cstddef>
#include <cstdint>

#include "bdd/config.hpp"
#include "bdd/detail/detector_snapshot.hpp"
#include "bdd/detail/deviation_snapshot.hpp"
#include "bdd/detail/epoch_snapshot.hpp"
#include "bdd/snapshot_format.hpp"

BDD_NAMESPACE_BEGIN

/// Writes the whole state of a configured monitor (bdd::detector, bdd::deviation_detector or bdd::epoch_detector) to
/// `buffer`, snapshot_size<Monitor>() bytes. Refuses an unconfigured monitor (not_configured) and a
/// buffer of fewer bytes (buffer_too_small), writing nothing.
template <typename Monitor>
snapshot_status save_snapshot(const Monitor& monitor, std::uint8_t* buffer, std::size_t capacity) noexcept {
  return detail::snapshot_traits<Monitor>::access::save(monitor, buffer, capacity);
}

/// Restores a snapshot into a monitor configured exactly as the one that was saved. Checks, in this
/// order: the monitor is configured, the magic, the version, the length against `size`, the CRC-32,
/// the kind, shape, Value type and mode, the configuration's fingerprint, then the contents; any
/// refusal leaves the monitor unchanged. ok: the monitor continues as the saved one would have.
template <typename Monitor>
snapshot_status restore_snapshot(Monitor& monitor, const std::uint8_t* data, std::size_t size) noexcept {
  return detail::snapshot_traits<Monitor>::access::restore(monitor, data, size);
}

/// The configuration fingerprint a snapshot of this monitor carries (0 if it is not configured).
template <typename Monitor>
std::uint32_t snapshot_fingerprint(const Monitor& monitor) noexcept {
  return detail::snapshot_traits<Monitor>::access::fingerprint(monitor);
}

BDD_NAMESPACE_END

#endif  // BDD_SNAPSHOT_HPP
