// SPDX-License-Identifier: MIT
// Bare-metal firmware example: the detector in a "control loop" on a Cortex-M, checked against the
// host. Built with -ffreestanding -fno-exceptions -fno-rtti -nostdlib: no C library at all.
//
// It replays two stored random-walk trajectories (clean, and spoofed by a learning adversary) through
// bdd::detector<11, 3, q16_16> and <11, 3, float> configured from the exported Q-hat, compares every
// verdict with the host's (Q16.16: breach, cell, sign and raw largest mean bit for bit; float: the same
// flags and cell, the mean within 1e-6 relative), prints the results over semihosting and exits with
// 0 when everything matches, 1 otherwise.
//
// A power cut in the middle: after those checks it feeds the first part of the spoofed trajectory,
// saves a snapshot to RAM that the reset keeps (bdd_retained, the linker script's), and resets the
// board. Booting again, it finds the snapshot, configures the detector as always, restores, feeds
// the rest, and must reach the host's verdict and the host's very snapshot bytes (their CRC-32).
//
// Tables in flash: a run-time Q16.16 detector of the same shape whose buffer holds only the cells
// reads Q-hat and gamma * V-hat where the exported header keeps them (constant arrays: .rodata, in
// flash), and must give the same verdicts and snapshot bytes as the compile-time detector.
#include <bdd/detector.hpp>
#include <bdd/extents.hpp>
#include <bdd/snapshot.hpp>

#include "print.hpp"
#include "q_hat.hpp"
#include "trajectories.hpp"

extern "C" [[noreturn]] void bdd_board_reset();

using q16_monitor = bdd::detector<11, 3, bdd::q16_16>;
// What survives the reset: whether the checks before it passed, and the snapshot.
struct retained_state {
  std::uint32_t checks_before_reset_passed;
  std::uint8_t snapshot[bdd::snapshot_size<q16_monitor>()];
};
static_assert(sizeof(retained_state) <= 1024, "the linker scripts keep 1 KiB at the top of RAM");
extern "C" retained_state bdd_retained;  // placed by the linker script, outside every section

namespace {

// Static storage: the detectors live in .bss, placed by the linker, not on the stack.
q16_monitor q16_detector;
bdd::detector<11, 3, float> f32_detector;
using borrowing_monitor = bdd::dynamic_detector<bdd::q16_16>;
borrowing_monitor borrowing_detector;
alignas(bdd::storage_alignment) unsigned char cells_only[borrowing_monitor::storage_bytes(
    bdd_firmware_q::states, bdd_firmware_q::actions, bdd::table_storage::borrowed)];

// "<kind><name>: breach=B cell=(x,u)", the part both arithmetics print.
template <typename Verdict>
void put_verdict(const char* kind, const char* name, const Verdict& v) {
  put(kind);
  put(name);
  put(": breach=");
  put_int(v.breach);
  put(" cell=(");
  put_int(static_cast<long long>(v.x));
  put(",");
  put_int(static_cast<long long>(v.u));
  put(")");
}

float relative_error(float a, float b) {
  const float d = a > b ? a - b : b - a;
  const float m = b > 0 ? b : -b;
  return m > 0 ? d / m : d;
}

// Q16.16 is configured from the exported raw tables (no double arithmetic), float from the double
// ones; the host's verdicts come from configure_from_double, so the Q16.16 run also proves that both
// configurations give the same detector.
bdd::status configure(q16_monitor& d) {
  return d.configure_from_raw(bdd_firmware_q::q_hat_q16_16, bdd_firmware_q::discounted_value_q16_16,
                              bdd_firmware_q::bound_q16_16);
}
bdd::status configure(borrowing_monitor& d) {
  return d.configure_from_raw(&bdd_firmware_q::q_hat_q16_16[0][0], bdd_firmware_q::discounted_value_q16_16,
                              bdd_firmware_q::bound_q16_16);
}
bdd::status configure(bdd::detector<11, 3, float>& d) {
  return d.configure_from_double(bdd_firmware_q::q_hat, bdd_firmware_q::gamma, bdd_firmware_q::epsilon_bar);
}

// Feeds transitions [from, to) of a trajectory.
template <typename Detector, typename Reward>
bool feed(Detector& d, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps], unsigned from, unsigned to,
          Reward to_reward) {
  for (unsigned k = from; k < to; ++k) {
    const auto& t = tr[k];
    if (d.update(t.x, t.u, to_reward(t.reward), t.x_next) != bdd::status::ok) return false;
  }
  return true;
}
template <typename Detector, typename Reward>
bool replay(Detector& d, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps], Reward to_reward) {
  return configure(d) == bdd::status::ok && feed(d, tr, 0, bdd_firmware_data::steps, to_reward);
}
bdd::q16_16 q16_reward(unsigned r) { return bdd::q16_16(static_cast<int>(r)); }

// The CRC-32 that ends a snapshot of the detector: equal to the host's, the bytes are the host's.
// The snapshot is written to the retained region (what it holds is rewritten before every reset).
template <typename Monitor>
bool snapshot_matches_host(const Monitor& d, std::uint32_t host_crc) {
  std::uint8_t* const bytes = bdd_retained.snapshot;
  constexpr unsigned size = sizeof bdd_retained.snapshot;
  if (bdd::save_snapshot(d, bytes, size) != bdd::snapshot_status::ok) return false;
  std::uint32_t crc = 0;
  for (unsigned k = 0; k < 4; ++k) crc |= static_cast<std::uint32_t>(bytes[size - 4 + k]) << (8 * k);
  return crc == host_crc;
}

// Another context (a lower-priority task, a debugger hook) takes a consistent verdict this way: it
// masks the interrupt that calls update() -- here all of them -- only while it copies the detector (a
// plain, trivially copyable object), and runs check() on the copy with interrupts enabled, so the
// masked time is one copy of sizeof(detector) bytes, not a check().
template <typename Detector>
bdd::verdict<typename Detector::value_type> consistent_check(const Detector& d) {
#if defined(__riscv)
  __asm volatile(".option push\n\t.option arch, +zicsr\n\tcsrci mstatus, 8\n\t.option pop" ::: "memory");  // MIE off
  const Detector copy = d;
  __asm volatile(".option push\n\t.option arch, +zicsr\n\tcsrsi mstatus, 8\n\t.option pop" ::: "memory");
#else
  __asm volatile("cpsid i" ::: "memory");
  const Detector copy = d;
  __asm volatile("cpsie i" ::: "memory");
#endif
  return copy.check();
}

template <typename Monitor>
bool matches_host(const Monitor& d, const bdd::verdict<bdd::q16_16>& v, const bdd_firmware_data::expected_q16& want) {
  return v.breach == want.breach && v.x == want.x && v.u == want.u && v.sign == want.sign &&
         v.statistic.raw() == want.statistic_raw && v.cells_kept == want.cells_kept &&
         snapshot_matches_host(d, want.snapshot_crc);
}

bool run_q16(const char* name, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps],
             const bdd_firmware_data::expected_q16& want) {
  const bool fed = replay(q16_detector, tr, q16_reward);
  const auto v = consistent_check(q16_detector);
  const bool ok = fed && matches_host(q16_detector, v, want);
  put_verdict("q16_16 ", name, v);
  put(" statistic_raw=");
  put_int(v.statistic.raw());
  put(" host=");
  put_int(want.statistic_raw);
  put(ok ? " ok\n" : " MISMATCH\n");
  flush();
  return ok;
}

// The run-time detector on the tables in flash (init again: every run starts from clear cells).
bool run_borrowing(const char* name, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps],
                   const bdd_firmware_data::expected_q16& want) {
  const bool initialised =
      borrowing_detector.init(bdd_firmware_q::states, bdd_firmware_q::actions, cells_only, sizeof cells_only,
                              bdd::table_storage::borrowed) == bdd::storage_status::ok;
  const bool fed = initialised && borrowing_detector.borrows_tables() && replay(borrowing_detector, tr, q16_reward);
  const auto v = borrowing_detector.check();
  const bool ok = fed && matches_host(borrowing_detector, v, want);
  put_verdict("q16_16, tables in flash ", name, v);
  put(ok ? " same verdict and snapshot as the host ok\n" : " MISMATCH\n");
  flush();
  return ok;
}

bool run_f32(const char* name, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps],
             const bdd_firmware_data::expected_f32& want) {
  const bool fed = replay(f32_detector, tr, [](unsigned r) { return static_cast<float>(r); });
  const auto v = f32_detector.check();
  const float err = relative_error(v.statistic, want.statistic);
  const bool ok = fed && v.breach == want.breach && v.x == want.x && v.u == want.u && v.sign == want.sign &&
                  v.cells_kept == want.cells_kept && err <= 1e-6f;
  put_verdict("float  ", name, v);
  put(" statistic*1e6=");
  put_int(static_cast<long long>(v.statistic * 1e6f));
  put(v.statistic == want.statistic ? " (bit-identical to host)" : " (within 1e-6 of host)");
  put(ok ? " ok\n" : " MISMATCH\n");
  flush();
  return ok;
}

// Where the power is cut: after this many transitions of the spoofed trajectory.
constexpr unsigned cut_at = 1234;

[[noreturn]] void save_and_reset(bool checks_passed) {
  bool ok = checks_passed && configure(q16_detector) == bdd::status::ok &&
            feed(q16_detector, bdd_firmware_data::spoofed, 0, cut_at, q16_reward);
  ok = ok && bdd::save_snapshot(q16_detector, bdd_retained.snapshot, sizeof bdd_retained.snapshot) ==
                 bdd::snapshot_status::ok;
  bdd_retained.checks_before_reset_passed = ok ? 1u : 0u;
  put("snapshot of the spoofed trajectory at t=");
  put_int(cut_at);
  put(ok ? " saved to retained RAM; resetting\n" : " FAILED; resetting\n");
  flush();
  bdd_board_reset();
}

// After the reset: the detector is back to zero bytes (.bss), the snapshot still in retained RAM.
bool restore_and_finish() {
  // unconfigured, it refuses the snapshot: configure first, as at every boot
  bool ok = bdd::restore_snapshot(q16_detector, bdd_retained.snapshot, sizeof bdd_retained.snapshot) ==
            bdd::snapshot_status::not_configured;
  ok = configure(q16_detector) == bdd::status::ok && ok;
  const bdd::snapshot_status restored =
      bdd::restore_snapshot(q16_detector, bdd_retained.snapshot, sizeof bdd_retained.snapshot);
  ok = restored == bdd::snapshot_status::ok && q16_detector.samples() == cut_at && ok;
  ok = feed(q16_detector, bdd_firmware_data::spoofed, cut_at, bdd_firmware_data::steps, q16_reward) && ok;
  const auto v = q16_detector.check();
  ok = ok && matches_host(q16_detector, v, bdd_firmware_data::spoofed_q16);
  bdd_retained.snapshot[0] = 0;  // consumed: the next boot starts afresh
  put("after reset: restore=");
  put(bdd::to_string(restored));
  put_verdict(" q16_16 ", "spoofed", v);
  put(" statistic_raw=");
  put_int(v.statistic.raw());
  put(ok ? " same verdict and snapshot as the host ok\n" : " MISMATCH\n");
  flush();
  return ok;
}

}  // namespace

int main() {
  bdd::snapshot_header header;
  if (bdd::read_snapshot_header(bdd_retained.snapshot, sizeof bdd_retained.snapshot, header) ==
      bdd::snapshot_status::ok) {
    const bool ok = restore_and_finish() && bdd_retained.checks_before_reset_passed == 1u;
    put(ok ? "PASS\n" : "FAIL\n");
    flush();
    return ok ? 0 : 1;
  }
  bool ok = true;
  ok = run_q16("clean", bdd_firmware_data::clean, bdd_firmware_data::clean_q16) && ok;
  ok = run_q16("spoofed", bdd_firmware_data::spoofed, bdd_firmware_data::spoofed_q16) && ok;
  ok = run_borrowing("clean", bdd_firmware_data::clean, bdd_firmware_data::clean_q16) && ok;
  ok = run_borrowing("spoofed", bdd_firmware_data::spoofed, bdd_firmware_data::spoofed_q16) && ok;
  ok = run_f32("clean", bdd_firmware_data::clean, bdd_firmware_data::clean_f32) && ok;
  ok = run_f32("spoofed", bdd_firmware_data::spoofed, bdd_firmware_data::spoofed_f32) && ok;
  save_and_reset(ok);
}
