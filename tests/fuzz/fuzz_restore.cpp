// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_restore.cpp -- libFuzzer target: restore into run-time-shaped monitors
// (bdd::dynamic_detector, bdd::dynamic_epoch_detector; a shape of 1-6 states by 1-4 actions from the
// input; paper, sequential and epoch; Q16.16, float and double) of snapshots a stream from the input
// wrote and the input then edited field by field: a cell's T (t_c moved with it, so that the counts
// still sum), a cell's sum (zeros of either sign, the limits, NaN, the cell's own values shifted), the
// alarm record's fields (raised, its sample at t_c or before, its cell, sign, statistic, threshold),
// or any bytes; resealed (the CRC), restored into a fresh monitor. Asserted after an accepted restore:
// the monitor saves back as exactly those bytes; the latch holds (breached() whenever check()
// declares a breach at a t_c the latch tests); a raised record names a cell of the shape, a sign of
// +-1, a sample the stream had reached and a statistic that reaches its threshold; and every state
// the monitor reaches from there, 40 samples on, saves and restores into a twin as the same bytes.
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "fuzz_input.hpp"

namespace {

using bytes = std::vector<std::uint8_t>;

void put(bytes& b, std::size_t at, std::uint64_t v, unsigned width) {
  for (unsigned k = 0; k < width && at + k < b.size(); ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
std::uint64_t get(const bytes& b, std::size_t at, unsigned width) {
  std::uint64_t v = 0;
  for (unsigned k = 0; k < width && at + k < b.size(); ++k) v |= std::uint64_t{b[at + k]} << (8 * k);
  return v;
}

template <typename Monitor>
bytes saved(const Monitor& m) {
  bytes b(bdd::snapshot_size(m));
  FUZZ_CHECK(bdd::save_snapshot(m, b.data(), b.size()) == bdd::snapshot_status::ok);
  return b;
}

template <typename Monitor>
constexpr bool is_epoch =
    !std::is_same_v<decltype(std::declval<const Monitor&>().alarm()), bdd::alarm_record<typename Monitor::value_type>>;

// A monitor on its own storage (the shape's exact need), configured one way for the mode.
template <typename Monitor>
struct owned {
  std::vector<std::uint64_t> words;
  std::unique_ptr<Monitor> m = std::make_unique<Monitor>();
  owned(std::size_t states, std::size_t actions, std::uint64_t warm_up) {
    words.resize(Monitor::storage_bytes(states, actions) / 8 + 1);
    FUZZ_CHECK(m->init(states, actions, words.data(), words.size() * 8) == bdd::storage_status::ok);
    std::vector<double> q(states * actions);
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<double>(i % 5) / 4.0;
    bdd::sequential_options o;
    o.sigma = 0.5;
    bdd::status s;
    if constexpr (is_epoch<Monitor>) {
      s = m->configure_from_double(q.data(), 0.5, 0.2, 8 + warm_up % 24, o);
    } else if constexpr (Monitor::threshold_type::prunes) {
      s = m->configure_from_double(q.data(), 0.5, 0.2, warm_up);
    } else {
      s = m->configure_from_double(q.data(), 0.5, 0.2, warm_up, o);
    }
    FUZZ_CHECK(s == bdd::status::ok);
  }
};

// The warm-ups a run may have (a few, so that the kept monitors cover them): none, 1, 5, 37.
constexpr std::uint64_t warm_ups[4] = {0, 1, 5, 37};

// Configured monitors kept from run to run (configuring the sequential and epoch modes builds
// threshold tables in double: the bulk of a run's time), each reset() before use -- the state a fresh
// configuration gives, refusal counts included. Three roles: the source, the target, the twin.
template <typename Monitor>
Monitor& fresh(int role, std::size_t states, std::size_t actions, unsigned warm_up_index) {
  static std::vector<std::unique_ptr<owned<Monitor>>> kept(3 * 6 * 4 * 4);
  const std::size_t key =
      ((static_cast<std::size_t>(role) * 6 + (states - 1)) * 4 + (actions - 1)) * 4 + warm_up_index % 4;
  auto& slot = kept[key];
  if (!slot) slot = std::make_unique<owned<Monitor>>(states, actions, warm_ups[warm_up_index % 4]);
  slot->m->reset();
  return *slot->m;
}

template <typename Monitor>
bool latch_holds(const Monitor& m) {
  const auto v = m.check();
  if constexpr (is_epoch<Monitor>) {
    return !v.breach || m.breached();
  } else {
    const std::uint64_t from = m.min_samples() > 1 ? m.min_samples() : 1;
    return !(v.breach && m.samples() >= from) || m.breached();
  }
}

template <typename Monitor>
bool record_plausible(const Monitor& m) {
  const auto a = m.alarm();
  if (!a.raised) return !m.breached();
  const bool reaches = !(a.statistic < a.threshold);
  return a.x < m.state_count() && a.u < m.action_count() && (a.sign == 1 || a.sign == -1) && a.sample <= m.samples() &&
         a.sample >= 1 && reaches;
}

template <typename Monitor>
void run(fuzz::input& in) {
  using value = typename Monitor::value_type;
  constexpr std::size_t value_bytes = sizeof(value), sum_bytes = 8;
  const std::size_t states = 1 + in.byte() % 6, actions = 1 + in.byte() % 4, cells = states * actions;
  const unsigned warm_up = in.byte() % 4;
  Monitor& source = fresh<Monitor>(0, states, actions, warm_up);
  const unsigned samples = 2u * in.byte();
  for (unsigned k = 0; k < samples; ++k) {
    const std::size_t x = in.byte() % states, u = in.byte() % actions, next = in.byte() % states;
    const std::uint8_t r = in.byte();
    (void)source.update(x, u, value(r == 255 ? 60.0 : static_cast<double>(static_cast<std::int8_t>(r)) / 16.0), next);
  }
  bytes b = saved(source);
  // The first bank's fields (detector_snapshot.hpp's layout): t_c, the record, the cells.
  const std::size_t t_c_at = 32, record_at = 40, cells_at = record_at + 18 + 2 * value_bytes;
  for (int edits = 1 + in.byte() % 4; edits > 0 && !in.empty(); --edits) {
    const std::uint8_t kind = in.byte() % 5;
    const std::size_t cell = in.byte() % cells, at = cells_at + 12 * cell;
    if (kind == 0) {  // a cell's T, t_c moved by as much
      const std::uint64_t old_t = get(b, at, 4);
      const std::uint8_t pick = in.byte() % 4;
      const std::uint64_t t = pick == 0 ? 0 : pick == 1 ? old_t + 1 : pick == 2 ? (old_t ? old_t - 1 : 0) : in.bits(4);
      put(b, at, t, 4);
      put(b, t_c_at, get(b, t_c_at, 8) + t - old_t, 8);
    } else if (kind == 1) {  // a cell's sum
      const std::uint8_t pick = in.byte() % 6;
      std::uint64_t v = get(b, at + 4, sum_bytes);
      if (pick == 0) v = 0;
      if (pick == 1) v = std::is_same_v<value, float> ? 0x80000000u : std::uint64_t{1} << 63;  // -0
      if (pick == 2) v = in.bits(8);
      if (pick == 3) v += in.byte() - 128;
      if (pick == 4) v ^= std::uint64_t{1} << (in.byte() % 64);
      if (pick == 5) v = std::is_same_v<value, double> ? 0x7FF8000000000000ull : 0x7FC00000u;  // NaN
      put(b, at + 4, v, sum_bytes);
    } else if (kind == 2) {  // the record raised on a cell, at t_c or before
      const std::uint64_t t_c = get(b, t_c_at, 8);
      b[record_at] = 1;
      put(b, record_at + 1, in.byte() % 2 ? t_c : t_c - in.byte() % 8, 8);
      put(b, record_at + 9, cell / actions, 4);
      put(b, record_at + 13, cell % actions, 4);
      b[record_at + 17] = in.byte() % 2 ? 1 : 0xFF;
    } else if (kind == 3) {  // the record's statistic or threshold
      put(b, record_at + 18 + (in.byte() % 2) * value_bytes, in.bits(value_bytes), static_cast<unsigned>(value_bytes));
    } else {  // any bytes
      const std::size_t where = static_cast<std::size_t>(in.bits(2)) % b.size();
      const unsigned width = 1u << (in.byte() % 4);
      put(b, where, in.bits(width), width);
    }
  }
  put(b, b.size() - 4, bdd::detail::crc32(b.data(), b.size() - 4), 4);
  Monitor& target = fresh<Monitor>(1, states, actions, warm_up);
  const bytes before = saved(target);
  if (bdd::restore_snapshot(target, b.data(), b.size()) != bdd::snapshot_status::ok) {
    FUZZ_CHECK(saved(target) == before);
    return;
  }
  FUZZ_CHECK(saved(target) == b);
  FUZZ_CHECK(latch_holds(target));
  FUZZ_CHECK(record_plausible(target));
  Monitor& twin = fresh<Monitor>(2, states, actions, warm_up);
  for (std::size_t k = 0; k < 40; ++k) {
    const std::uint8_t r = in.byte();
    (void)target.update(in.byte() % states, in.byte() % actions,
                        value(r == 255 ? -60.0 : static_cast<double>(static_cast<std::int8_t>(r)) / 16.0),
                        in.byte() % states);
    FUZZ_CHECK(latch_holds(target));
    FUZZ_CHECK(record_plausible(target));
    if (k % 8 == 7 || in.empty()) {  // the state reached saves, and restores into a twin as itself
      const bytes now = saved(target);
      FUZZ_CHECK(bdd::restore_snapshot(twin, now.data(), now.size()) == bdd::snapshot_status::ok);
      FUZZ_CHECK(saved(twin) == now);
    }
    if (in.empty()) break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  fuzz::input in(data + 1, size - 1);
  using bdd::q16_16;
  switch (data[0] % 9) {
    case 0:
      run<bdd::dynamic_detector<q16_16>>(in);
      break;
    case 1:
      run<bdd::dynamic_detector<float>>(in);
      break;
    case 2:
      run<bdd::dynamic_detector<double>>(in);
      break;
    case 3:
      run<bdd::dynamic_detector<q16_16, bdd::sequential_threshold<q16_16>>>(in);
      break;
    case 4:
      run<bdd::dynamic_detector<float, bdd::sequential_threshold<float>>>(in);
      break;
    case 5:
      run<bdd::dynamic_detector<double, bdd::sequential_threshold<double>>>(in);
      break;
    case 6:
      run<bdd::dynamic_epoch_detector<q16_16>>(in);
      break;
    case 7:
      run<bdd::dynamic_epoch_detector<float>>(in);
      break;
    default:
      run<bdd::dynamic_epoch_detector<double>>(in);
      break;
  }
  return 0;
}
