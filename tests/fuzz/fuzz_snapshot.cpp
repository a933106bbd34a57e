// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_snapshot.cpp -- libFuzzer target: restore_snapshot and the host's decoder on hostile
// bytes. The first byte picks the monitor (Q16.16 paper detector, float sequential detector, double
// epoch detector, all configured one fixed way) and whether the harness reseals the snapshot --
// writes the monitor's own fingerprint, the length and a correct CRC-32 -- so that mutations reach
// the content checks behind the checksum. Asserted: a refused snapshot changes nothing (the
// monitor's own snapshot is the same bytes before and after); an accepted one is a state the monitor
// saves back as exactly those bytes, and that takes further samples; the decoder never reads out of
// bounds and reads every snapshot the library accepts.
#include <bdd/sim/snapshot_file.hpp>
#include <bdd/snapshot.hpp>
#include <cstdint>
#include <vector>

#include "fuzz_input.hpp"

namespace {

using bytes = std::vector<std::uint8_t>;
const double q[2][2] = {{1.0, 0.5}, {0.25, 2.0}};

template <typename Monitor>
bytes saved(const Monitor& m) {
  bytes b(bdd::snapshot_size<Monitor>);
  FUZZ_CHECK(bdd::save_snapshot(m, b.data(), b.size()) == bdd::snapshot_status::ok);
  return b;
}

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t select = data[0];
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
