// SPDX-License-Identifier: MIT
// The stack of every public call, callees and libgcc included, measured on the device by a painted
// watermark: the free stack below the caller is filled with a pattern, the call runs, and the lowest
// word no longer holding the pattern says how deep it went. Built per mode, arithmetic and shape:
//   STACK_MODE 0 paper mode (bdd::detector), 1 sequential mode, 2 the epoch detector;
//   STACK_VALUE 0 Q16.16, 1 float;   STACK_STATES x STACK_ACTIONS the table.
// Each call runs from a thunk of its own (a function called through a volatile pointer, so that
// nothing of it is inlined into the measuring frame); what is printed is the thunk's stack with all
// it calls, i.e. what a caller must have free below its own frame. update() is measured over whole
// streams (the warm-up, its end, the armed latch, an alarm raised at the warm-up's end and one raised
// while armed, the record's completion, refusals, the epoch detector's window restarts), from the
// stack pointer at its call: the deepest single call of the stream.
// Prints "stack <call> <bytes>" lines over semihosting; examples/firmware/stack_report.cmake reads them.
#include <bdd/detector.hpp>
#include <bdd/snapshot.hpp>

#include "monitor_mode.hpp"
#include "print.hpp"
#include "stack_watermark.hpp"

namespace {

constexpr std::size_t states = STACK_STATES, actions = STACK_ACTIONS, cells = states * actions;
#if STACK_VALUE == 1
using value = float;
#define BDD_PROBE_CONFIGURE configure_from_tables
#else
using value = bdd::q16_16;
#define BDD_PROBE_CONFIGURE configure_from_raw
#endif
using monitor_type = monitor_for_mode<STACK_MODE, states, actions, value>;
constexpr unsigned stream_samples = 8 * cells > 4000 ? 8 * cells : 4000;

monitor_type monitor;
bdd::detector<states, actions, value> tables_source;  // the tables configure_from_raw/_tables lend
// Q-hat in double, built at compile time so that it lies in flash: the micro:bit's 16 KB of RAM
// then still leave the deepest call its stack at 32x4.
struct double_table {
  double entries[states][actions];
};
constexpr double_table make_q_hat() {
  double_table t{};
  for (std::size_t x = 0; x < states; ++x) {
    for (std::size_t u = 0; u < actions; ++u) t.entries[x][u] = static_cast<double>((x * 7 + u * 3) % 20) / 4.0;
  }
  return t;
}
constexpr double_table q_hat_table = make_q_hat();
constexpr const double (&q_hat)[states][actions] = q_hat_table.entries;
value q_table[states][actions];
value discounted[states];
#if STACK_VALUE == 0
std::int32_t q_raw[states][actions];
std::int32_t discounted_raw[states];
#endif
std::uint8_t snapshot[bdd::snapshot_size<monitor_type>()];
volatile std::uintptr_t sink;  // keeps the observers' results
bdd::status configured = bdd::status::not_configured;

bool all_ok = true;
void report(const char* call, std::size_t bytes) {
  put("stack ");
  put(call);
  put(" ");
  put_int(static_cast<long long>(bytes));
  put("\n");
  flush();
}
void measure(const char* call, void (*fn)()) { report(call, stack_of(fn)); }
void expect(bool ok, const char* what) {
  if (ok) return;
  all_ok = false;
  put("stack probe FAILED: ");
  put(what);
  put("\n");
  flush();
}

// ---- the calls -----------------------------------------------------------------------------------
std::uint32_t lcg = 12345;
std::size_t below(std::uint32_t n) {
  lcg = lcg * 1664525u + 1013904223u;
  return ((lcg >> 16) * n) >> 16;
}
value reward(std::int32_t r) {
#if STACK_VALUE == 1
  return static_cast<value>(r);
#else
  return value::from_raw(r * 65536);
#endif
}

// The configurations: epsilon_bar tiny (an alarm at the warm-up's end) or 10 (an alarm only once the
// rewards are spoofed: |Q-hat - r - gamma V-hat| < 5 + 4 + 2.5 for clean samples).
double epsilon_bar = 10.0;
bdd::status configure_from_double() {
#if STACK_MODE == 2
  return monitor.configure_from_double(q_hat, 0.5, epsilon_bar, stream_samples / 8, bdd::sequential_options{});
#elif STACK_MODE == 1
  return monitor.configure_from_double(q_hat, 0.5, epsilon_bar, 0, bdd::sequential_options{});
#else
  return monitor.configure_from_double(q_hat, 0.5, epsilon_bar, stream_samples / 2);
#endif
}
bdd::status configure_from_tables() {
#if STACK_VALUE == 0
#define BDD_PROBE_TABLES q_raw, discounted_raw, tables_source.bound().raw()
#else
#define BDD_PROBE_TABLES q_table, discounted, tables_source.bound()
#endif
#if STACK_MODE == 2
  return monitor.BDD_PROBE_CONFIGURE(BDD_PROBE_TABLES, stream_samples / 8, bdd::sequential_options{});
#elif STACK_MODE == 1
  return monitor.BDD_PROBE_CONFIGURE(BDD_PROBE_TABLES, 0, bdd::sequential_options{});
#else
  return monitor.BDD_PROBE_CONFIGURE(BDD_PROBE_TABLES, stream_samples / 2);
#endif
}

// update(): a stream whose last quarter is spoofed (-100), with a refused sample every 64th. What a
// call of it takes is measured from the stack pointer at the call (the loop's frame lies above it).
bdd::status (monitor_type::*volatile update_fn)(std::size_t, std::size_t, value, std::size_t) = &monitor_type::update;
void stream() {
  lcg = 12345;
  for (unsigned k = 0; k < stream_samples; ++k) {
    const std::size_t x = below(states), u = below(actions), x_next = below(states);
    const std::int32_t r = k < stream_samples / 4 * 3 ? static_cast<std::int32_t>(below(5)) : -100;
    const std::size_t bad = k % 64 == 63 ? states : 0;  // an index out of range: refused
    update_sp = stack_pointer();
    sink = static_cast<std::uintptr_t>((monitor.*update_fn)(x + bad, u, reward(r), x_next));
  }
}
std::size_t deepest_update_call() {
  (void)stack_of(stream);
  return update_sp - lowest_written;
}

}  // namespace

int main() {
  expect(tables_source.configure_from_double(q_hat, 0.5, epsilon_bar, 0) == bdd::status::ok, "the table source");
  for (std::size_t x = 0; x < states; ++x) {
    for (std::size_t u = 0; u < actions; ++u) {
      q_table[x][u] = tables_source.q_hat(x, u);
#if STACK_VALUE == 0
      q_raw[x][u] = q_table[x][u].raw();
#endif
    }
    discounted[x] = tables_source.discounted_value(x);
#if STACK_VALUE == 0
    discounted_raw[x] = discounted[x].raw();
#endif
  }

  measure("configure_from_double", [] { configured = configure_from_double(); });
  expect(configured == bdd::status::ok, "configure_from_double");
#if STACK_VALUE == 0
  measure("configure_from_raw", [] { configured = configure_from_tables(); });
#else
  measure("configure_from_tables", [] { configured = configure_from_tables(); });
#endif
  expect(configured == bdd::status::ok, "configure from tables");
#if STACK_MODE != 2
  measure("configure", [] { configured = monitor.configure(q_table, value(0.5), value(10), stream_samples / 2); });
  expect(configured == bdd::status::ok, "configure");
#endif

  // update() over the streams: an alarm raised while armed, then (paper and sequential mode) one at
  // the warm-up's end.
  std::size_t deepest_update = 0;
  epsilon_bar = 10.0;
  expect(configure_from_double() == bdd::status::ok, "configure for the armed alarm");
  const std::size_t armed = deepest_update_call();
  expect(monitor.breached(), "an alarm while armed");
  deepest_update = armed > deepest_update ? armed : deepest_update;
#if STACK_MODE != 2
  epsilon_bar = 0.01;
  expect(configure_from_double() == bdd::status::ok, "configure for the warm-up's alarm");
  const std::size_t warm_up = deepest_update_call();
  expect(monitor.breached(), "an alarm at the warm-up's end");
  deepest_update = warm_up > deepest_update ? warm_up : deepest_update;
#endif
  report("update", deepest_update);

  // The observers, on a monitor that has alarmed.
  // Every field of the verdict and the record is read: reading one would let the compiler drop the
  // rest of the call (the mean's division) where it inlines it, and measure a call nobody makes.
  measure("check", [] {
    const auto v = monitor.check();
    sink = static_cast<std::uintptr_t>(v.breach) + v.x + v.u + v.cells_kept +
           static_cast<std::uintptr_t>(v.statistic > v.threshold) + static_cast<std::uintptr_t>(v.sign);
  });
  measure("alarm", [] {
    const auto a = monitor.alarm();
    sink = static_cast<std::uintptr_t>(a.sample) + a.x + a.u + static_cast<std::uintptr_t>(a.statistic > a.threshold) +
           static_cast<std::uintptr_t>(a.sign);
  });
  measure("breached", [] { sink = monitor.breached(); });
  measure("mean", [] { sink = static_cast<std::uintptr_t>(monitor.mean(states - 1, actions - 1) > value(0)); });
  measure("visits", [] { sink = monitor.visits(states - 1, actions - 1); });
  measure("rejections", [] { sink = monitor.rejections(bdd::status::bad_state); });
#if STACK_MODE != 2
  measure("sum_as_double", [] { sink = monitor.sum_as_double(states - 1, actions - 1) > 0.0; });
  measure("pruned", [] { sink = monitor.pruned(0, 0); });
#endif
  measure("save_snapshot",
          [] { sink = static_cast<std::uintptr_t>(bdd::save_snapshot(monitor, snapshot, sizeof snapshot)); });
  measure("read_snapshot_header", [] {
    bdd::snapshot_header h{};
    sink = static_cast<std::uintptr_t>(bdd::read_snapshot_header(snapshot, sizeof snapshot, h));
  });
  measure("restore_snapshot",
          [] { sink = static_cast<std::uintptr_t>(bdd::restore_snapshot(monitor, snapshot, sizeof snapshot)); });
  expect(sink == static_cast<std::uintptr_t>(bdd::snapshot_status::ok), "the snapshot restored");
#if STACK_MODE != 2
  measure("reset", [] { monitor.reset(); });
#endif

  bdd_semihost_write(all_ok ? "stack probe done\n" : "stack probe FAILED\n");
  return all_ok ? 0 : 1;
}
