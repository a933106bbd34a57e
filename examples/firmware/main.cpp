// SPDX-License-Identifier: MIT
// Bare-metal firmware example: the detector in a "control loop" on a Cortex-M, checked against the
// host. Built with -ffreestanding -fno-exceptions -fno-rtti -nostdlib: no C library at all.
//
// It replays two stored random-walk trajectories (clean, and spoofed by a learning adversary) through
// bdd::detector<11, 3, q16_16> and <11, 3, float> configured from the exported Q-hat, compares every
// verdict with the host's (Q16.16: breach, cell, sign and raw largest mean bit for bit; float: the same
// flags and cell, the mean within 1e-6 relative), prints the results over semihosting and exits with
// 0 when everything matches, 1 otherwise.
#include <bdd/detector.hpp>

#include "q_hat.hpp"
#include "trajectories.hpp"

extern "C" void bdd_semihost_write(const char* text);

namespace {

// Static storage: the detectors live in .bss, placed by the linker, not on the stack.
bdd::detector<11, 3, bdd::q16_16> q16_detector;
bdd::detector<11, 3, float> f32_detector;

char line[160];
unsigned used = 0;
void put(const char* s) {
  while (*s && used + 1 < sizeof line) line[used++] = *s++;
}
void put_int(long long v) {
  char digits[24];
  int n = 0;
  const bool negative = v < 0;
  unsigned long long m = negative ? 0ull - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
  do {
    digits[n++] = static_cast<char>('0' + m % 10);
    m /= 10;
  } while (m != 0);
  if (negative) put("-");
  while (n > 0) {
    const char c[2] = {digits[--n], 0};
    put(c);
  }
}
void flush() {
  line[used] = 0;
  bdd_semihost_write(line);
  used = 0;
}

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
bdd::status configure(bdd::detector<11, 3, bdd::q16_16>& d) {
  return d.configure_from_raw(bdd_firmware_q::q_hat_q16_16, bdd_firmware_q::discounted_value_q16_16,
                              bdd_firmware_q::bound_q16_16);
}
bdd::status configure(bdd::detector<11, 3, float>& d) {
  return d.configure_from_double(bdd_firmware_q::q_hat, bdd_firmware_q::gamma, bdd_firmware_q::epsilon_bar);
}

template <typename Detector, typename Reward>
bool replay(Detector& d, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps], Reward to_reward) {
  if (configure(d) != bdd::status::ok) return false;
  for (const auto& t : tr) {
    if (d.update(t.x, t.u, to_reward(t.reward), t.x_next) != bdd::status::ok) return false;
  }
  return true;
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

bool run_q16(const char* name, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps],
             const bdd_firmware_data::expected_q16& want) {
  const bool fed = replay(q16_detector, tr, [](unsigned r) { return bdd::q16_16(static_cast<int>(r)); });
  const auto v = consistent_check(q16_detector);
  const bool ok = fed && v.breach == want.breach && v.x == want.x && v.u == want.u && v.sign == want.sign &&
                  v.max_abs_mean.raw() == want.max_abs_mean_raw && v.cells_kept == want.cells_kept;
  put_verdict("q16_16 ", name, v);
  put(" max_abs_mean_raw=");
  put_int(v.max_abs_mean.raw());
  put(" host=");
  put_int(want.max_abs_mean_raw);
  put(ok ? " ok\n" : " MISMATCH\n");
  flush();
  return ok;
}

bool run_f32(const char* name, const bdd_firmware_data::transition (&tr)[bdd_firmware_data::steps],
             const bdd_firmware_data::expected_f32& want) {
  const bool fed = replay(f32_detector, tr, [](unsigned r) { return static_cast<float>(r); });
  const auto v = f32_detector.check();
  const float err = relative_error(v.max_abs_mean, want.max_abs_mean);
  const bool ok = fed && v.breach == want.breach && v.x == want.x && v.u == want.u && v.sign == want.sign &&
                  v.cells_kept == want.cells_kept && err <= 1e-6f;
  put_verdict("float  ", name, v);
  put(" max_abs_mean*1e6=");
  put_int(static_cast<long long>(v.max_abs_mean * 1e6f));
  put(v.max_abs_mean == want.max_abs_mean ? " (bit-identical to host)" : " (within 1e-6 of host)");
  put(ok ? " ok\n" : " MISMATCH\n");
  flush();
  return ok;
}

}  // namespace

int main() {
  bool ok = true;
  ok = run_q16("clean", bdd_firmware_data::clean, bdd_firmware_data::clean_q16) && ok;
  ok = run_q16("spoofed", bdd_firmware_data::spoofed, bdd_firmware_data::spoofed_q16) && ok;
  ok = run_f32("clean", bdd_firmware_data::clean, bdd_firmware_data::clean_f32) && ok;
  ok = run_f32("spoofed", bdd_firmware_data::spoofed, bdd_firmware_data::spoofed_f32) && ok;
  put(ok ? "PASS\n" : "FAIL\n");
  flush();
  return ok ? 0 : 1;
}
