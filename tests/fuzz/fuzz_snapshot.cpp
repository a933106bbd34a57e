// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_snapshot.cpp -- libFuzzer target: restore_snapshot and the host's decoder on hostile
// bytes. The first byte picks the monitor (Q16.16 paper detector, float sequential detector, double
// epoch detector, all configured one fixed way) and whether the harness reseals the snapshot --
// writes the monitor's own fingerprint, the length and a correct CRC-32 -- so that mutations reach
// the content checks behind the checksum. Asserted: a refused snapshot changes nothing (the
// monitor's own snapshot is the same bytes before and after); an accepted one is a state the monitor
// saves back as exactly those bytes, and that takes further samples; the decoder never reads out of
// bounds and reads every snapshot the library accepts.
//
// With bit 3 of the first byte set, the input instead drives a stream of samples into one of nine
// 9x4 monitors (36 cells: two words of warm-up bits; paper, sequential and epoch, in Q16.16, float
// and double), saves it, edits the snapshot (byte, 32-bit and 64-bit writes at chosen offsets),
// reseals it and restores it into a fresh monitor. Asserted besides: after an accepted restore the
// latch holds -- breached() is true whenever check() declares a breach at a t_c the latch tests.
#include <bdd/sim/snapshot_file.hpp>
#include <bdd/snapshot.hpp>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "fuzz_input.hpp"

namespace {

using bytes = std::vector<std::uint8_t>;
const double q[2][2] = {{1.0, 0.5}, {0.25, 2.0}};

template <typename Monitor>
bytes saved(const Monitor& m) {
  bytes b(bdd::snapshot_size<Monitor>());
  FUZZ_CHECK(bdd::save_snapshot(m, b.data(), b.size()) == bdd::snapshot_status::ok);
  return b;
}

// Whether a monitor has a warm-up (a detector; the epoch detector's banks test from their first sample).
template <typename Monitor, typename = void>
struct requires_min_samples : std::false_type {};
template <typename Monitor>
struct requires_min_samples<Monitor, std::void_t<decltype(std::declval<const Monitor&>().min_samples())>>
    : std::true_type {};

void put_u32(bytes& b, std::size_t at, std::uint32_t v) {
  for (unsigned k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

template <typename Monitor>
void run(Monitor& m, bytes b, bool reseal) {
  using value = typename Monitor::value_type;
  // some evidence first, so that "unchanged" means something
  for (std::size_t k = 0; k < 7; ++k) (void)m.update(k % 2, (k / 2) % 2, value(1), (k + 1) % 2);
  if (reseal && b.size() >= 32) {
    put_u32(b, 20, static_cast<std::uint32_t>(b.size()));
    put_u32(b, 24, bdd::snapshot_fingerprint(m));
    const std::uint32_t crc = bdd::detail::crc32(b.data(), b.size() - 4);
    put_u32(b, b.size() - 4, crc);
  }
  const bytes before = saved(m);
  const bdd::snapshot_status s = bdd::restore_snapshot(m, b.data(), b.size());
  std::string text, error;
  const bool described = bdd::sim::describe_snapshot(b, "fuzz", text, error);
  if (s != bdd::snapshot_status::ok) {
    FUZZ_CHECK(saved(m) == before);
    return;
  }
  FUZZ_CHECK(described);
  const bytes after = saved(m);
  FUZZ_CHECK(after.size() <= b.size() &&
             bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(after.size())) == after);
  for (std::size_t k = 0; k < 40; ++k) (void)m.update(k % 2, k % 2, value(static_cast<double>(k % 5) - 2.0), 0);
  FUZZ_CHECK(bdd::restore_snapshot(m, after.data(), after.size()) == bdd::snapshot_status::ok);
  FUZZ_CHECK(saved(m) == after);
}

// The latch invariant a restored monitor must keep: check() declaring a breach at a t_c the latch
// tests means breached().
template <typename Monitor>
bool latch_holds(const Monitor& m) {
  const auto v = m.check();
  if constexpr (requires_min_samples<Monitor>::value) {
    const std::uint64_t from = m.min_samples() > 1 ? m.min_samples() : 1;
    return !(v.breach && m.samples() >= from) || m.breached();
  } else {
    return !v.breach || m.breached();
  }
}

// A stream from the input, a snapshot of it, edits, a reseal and a restore into a fresh monitor.
template <typename Monitor, typename Configure>
void run_generated(fuzz::input& in, Configure configure) {
  using value = typename Monitor::value_type;
  auto source = std::make_unique<Monitor>();
  configure(*source);
  const unsigned samples = 4u * in.byte();
  for (unsigned k = 0; k < samples; ++k) {
    const std::size_t x = in.byte() % 9, u = in.byte() % 4, next = in.byte() % 9;
    const std::uint8_t b = in.byte();
    const double r = b == 255 ? 100.0 : static_cast<double>(static_cast<std::int8_t>(b)) / 16.0;
    (void)source->update(x, u, value(r), next);
  }
  bytes b = saved(*source);
  while (!in.empty()) {
    const std::size_t at = static_cast<std::size_t>(in.bits(2)) % b.size();
    const unsigned width = 1u << (in.byte() % 4);  // 1, 2, 4 or 8 bytes
    const std::uint64_t v = in.bits(width);
    for (unsigned k = 0; k < width && at + k < b.size(); ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
  }
  const std::uint32_t crc = bdd::detail::crc32(b.data(), b.size() - 4);
  put_u32(b, b.size() - 4, crc);
  auto target = std::make_unique<Monitor>();
  configure(*target);
  const bytes before = saved(*target);
  if (bdd::restore_snapshot(*target, b.data(), b.size()) != bdd::snapshot_status::ok) {
    FUZZ_CHECK(saved(*target) == before);
    return;
  }
  FUZZ_CHECK(saved(*target) == b);
  FUZZ_CHECK(latch_holds(*target));
  for (std::size_t k = 0; k < 50; ++k) {
    (void)target->update(k % 9, k % 4, value(static_cast<double>(k % 7) - 3.0), (k * 5) % 9);
    FUZZ_CHECK(latch_holds(*target));
  }
}

const double q9x4[9][4] = {};

void run_generated(std::uint8_t select, fuzz::input& in) {
  bdd::sequential_options o;
  o.sigma = 0.5;
  const auto paper = [](auto& m) { FUZZ_CHECK(m.configure_from_double(q9x4, 0.5, 0.2, 60) == bdd::status::ok); };
  const auto sequential = [&](auto& m) {
    FUZZ_CHECK(m.configure_from_double(q9x4, 0.5, 0.2, 0, o) == bdd::status::ok);
  };
  const auto epoch = [&](auto& m) { FUZZ_CHECK(m.configure_from_double(q9x4, 0.5, 0.2, 40, o) == bdd::status::ok); };
  switch ((select >> 4) % 9) {
    case 0:
      return run_generated<bdd::detector<9, 4, bdd::q16_16>>(in, paper);
    case 1:
      return run_generated<bdd::detector<9, 4, float>>(in, paper);
    case 2:
      return run_generated<bdd::detector<9, 4, double>>(in, paper);
    case 3:
      return run_generated<bdd::detector<9, 4, bdd::q16_16, bdd::sequential_threshold<bdd::q16_16>>>(in, sequential);
    case 4:
      return run_generated<bdd::detector<9, 4, float, bdd::sequential_threshold<float>>>(in, sequential);
    case 5:
      return run_generated<bdd::detector<9, 4, double, bdd::sequential_threshold<double>>>(in, sequential);
    case 6:
      return run_generated<bdd::epoch_detector<9, 4, bdd::q16_16>>(in, epoch);
    case 7:
      return run_generated<bdd::epoch_detector<9, 4, float>>(in, epoch);
    default:
      return run_generated<bdd::epoch_detector<9, 4, double>>(in, epoch);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t select = data[0];
  if ((select & 8) != 0) {
    fuzz::input in(data + 1, size - 1);
    run_generated(select, in);
    return 0;
  }
  const bytes b(data + 1, data + size);
  const bool reseal = (select & 4) != 0;
  bdd::sequential_options o;
  o.sigma = 0.5;
  switch (select % 4) {
    case 0:
    case 3: {
      bdd::detector<2, 2, bdd::q16_16> d;
      FUZZ_CHECK(d.configure_from_double(q, 0.5, 0.1, 3) == bdd::status::ok);
      run(d, b, reseal);
      break;
    }
    case 1: {
      bdd::detector<2, 2, float, bdd::sequential_threshold<float>> d;
      FUZZ_CHECK(d.configure_from_double(q, 0.5, 0.1, 0, o) == bdd::status::ok);
      run(d, b, reseal);
      break;
    }
    default: {
      bdd::epoch_detector<2, 2, double> e;
      FUZZ_CHECK(e.configure_from_double(q, 0.5, 0.1, 4, o) == bdd::status::ok);
      run(e, b, reseal);
      break;
    }
  }
  return 0;
}
