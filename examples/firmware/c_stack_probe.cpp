// SPDX-License-Identifier: MIT
// The stack of every call of the C interface (bdd/bdd.h), callees and libgcc included, for each of
// its eighteen families: the nine tabular ones on an 11x3 table and the nine deviation detectors on
// 33 cells, measured by the painted watermark (stack_watermark.hpp). update() is measured over a
// whole stream (the warm-up, its end, the armed latch, an alarm raised by spoofed samples, a refused
// sample every 64th), from the stack pointer at its call. Prints "cstack <family> <call> <bytes>" lines
// over semihosting; examples/firmware/c_stack_report.cmake reads them.
#include <bdd/bdd.h>

#include "print.hpp"
#include "stack_watermark.hpp"

namespace {

constexpr std::size_t states = 11, actions = 3, cells = states * actions;
constexpr unsigned stream_samples = 4000;
constexpr std::size_t largest(std::size_t a, std::size_t b) { return a > b ? a : b; }
constexpr std::size_t buffer_words = largest(BDD_STORAGE_WORDS(BDD_F64, BDD_EPOCH, states, actions),
                                             BDD_DEVIATION_STORAGE_WORDS(BDD_F64, BDD_EPOCH, cells));
std::uint64_t buffer[buffer_words];
// a deviation detector fed a clean run, for calibration (paper and sequential mode only)
std::uint64_t clean_buffer[BDD_DEVIATION_STORAGE_WORDS(BDD_F64, BDD_SEQUENTIAL, cells)];
std::uint8_t snapshot[BDD_SNAPSHOT_SIZE(states, actions)];
double q_hat[cells];
std::int32_t q_raw[cells];
std::int32_t discounted_raw[states];
double reference[cells];
volatile long sink;  // keeps the results
bdd_detector* const table_monitor = reinterpret_cast<bdd_detector*>(buffer);
bdd_deviation_detector* const deviation_monitor = reinterpret_cast<bdd_deviation_detector*>(buffer);
bdd_deviation_detector* const clean_monitor = reinterpret_cast<bdd_deviation_detector*>(clean_buffer);

bool all_ok = true;
void report(const char* family, const char* call, std::size_t bytes) {
  put("cstack ");
  put(family);
  put(" ");
  put(call);
  put(" ");
  put_int(static_cast<long long>(bytes));
  put("\n");
  flush();
}
void expect(bool ok, const char* family, const char* what) {
  if (ok) return;
  all_ok = false;
  put("c stack probe FAILED: ");
  put(family);
  put(" ");
  put(what);
  put("\n");
  flush();
}

std::uint32_t lcg = 12345;
std::size_t below(std::uint32_t n) {
  lcg = lcg * 1664525u + 1013904223u;
  return ((lcg >> 16) * n) >> 16;
}
// The samples' values in each arithmetic: Q16.16 raw, float, double.
template <typename R>
R value_of(double v) {
  return static_cast<R>(v);
}
template <>
std::int32_t value_of<std::int32_t>(double v) {
  return static_cast<std::int32_t>(v * 65536.0);
}

// Paper mode warms up over half the stream, the epoch detector's window is an eighth of it, and
// sequential mode needs no warm-up; the last quarter of every stream is spoofed.
enum class mode { paper, sequential, epoch };
template <mode M>
constexpr std::uint64_t samples_for = M == mode::paper   ? stream_samples / 2
                                      : M == mode::epoch ? stream_samples / 8
                                                         : 0;
const bdd_calibration_options calibration = {0.05, 1.0, 2};

// ---- the tabular families: F_update(d, x, u, r, x_next) --------------------------------------------
#define BDD_TABLE_CALLS(F, R, M)                                                                         \
  struct F##_probe {                                                                                     \
    static constexpr const char* name = #F;                                                              \
    static void init() { sink = F##_init(table_monitor, states, actions, sizeof buffer); }               \
    static void configure() {                                                                            \
      sink = F##_configure_from_double(table_monitor, q_hat, 0.5, 10.0, samples_for<M>, nullptr);        \
    }                                                                                                    \
    static void update() {                                                                               \
      lcg = 12345;                                                                                       \
      for (unsigned k = 0; k < stream_samples; ++k) {                                                    \
        const std::size_t x = below(states), u = below(actions), x_next = below(states);                 \
        const double r = k < stream_samples / 4 * 3 ? static_cast<double>(below(5)) : -100.0;            \
        const std::size_t bad = k % 64 == 63 ? states : 0;                                               \
        update_sp = stack_pointer();                                                                     \
        sink = F##_update(table_monitor, x + bad, u, value_of<R>(r), x_next);                            \
      }                                                                                                  \
    }                                                                                                    \
    static void configuration() { sink = F##_configuration(table_monitor); }                             \
    static void breached() { sink = F##_breached(table_monitor); }                                       \
    static void alarm() {                                                                                \
      bdd_alarm a;                                                                                       \
      sink = F##_alarm(table_monitor, &a) + a.raised;                                                    \
    }                                                                                                    \
    static void check() {                                                                                \
      bdd_verdict v;                                                                                     \
      sink = F##_check(table_monitor, &v) + v.breach;                                                    \
    }                                                                                                    \
    static void samples() { sink = static_cast<long>(F##_samples(table_monitor)); }                      \
    static void rejections() { sink = static_cast<long>(F##_rejections(table_monitor, BDD_BAD_STATE)); } \
    static void snapshot_size() { sink = static_cast<long>(F##_snapshot_size(table_monitor)); }          \
    static void save() { sink = F##_save(table_monitor, snapshot, sizeof snapshot); }                    \
    static void restore() { sink = F##_restore(table_monitor, snapshot, sizeof snapshot); }              \
    static void reset() { sink = F##_reset(table_monitor); }                                             \
    static bool breached_now() { return F##_breached(table_monitor); }                                   \
  };
#define BDD_TABLE_RAW_CALLS(F, M)                                                                               \
  struct F##_raw_probe {                                                                                        \
    static void configure_raw() {                                                                               \
      sink = F##_configure_from_raw(table_monitor, q_raw, discounted_raw, 10 * 65536, samples_for<M>, nullptr); \
    }                                                                                                           \
    static void alarm_raw() {                                                                                   \
      bdd_alarm_q16 a;                                                                                          \
      sink = F##_alarm_raw(table_monitor, &a) + a.raised;                                                       \
    }                                                                                                           \
    static void check_raw() {                                                                                   \
      bdd_verdict_q16 v;                                                                                        \
      sink = F##_check_raw(table_monitor, &v) + v.breach;                                                       \
    }                                                                                                           \
    static void init_borrowed() { sink = F##_init_borrowed(table_monitor, states, actions, sizeof buffer); }    \
  };

BDD_TABLE_CALLS(bdd_q16_paper, std::int32_t, mode::paper)
BDD_TABLE_CALLS(bdd_q16_sequential, std::int32_t, mode::sequential)
BDD_TABLE_CALLS(bdd_q16_epoch, std::int32_t, mode::epoch)
BDD_TABLE_CALLS(bdd_f32_paper, float, mode::paper)
BDD_TABLE_CALLS(bdd_f32_sequential, float, mode::sequential)
BDD_TABLE_CALLS(bdd_f32_epoch, float, mode::epoch)
BDD_TABLE_CALLS(bdd_f64_paper, double, mode::paper)
BDD_TABLE_CALLS(bdd_f64_sequential, double, mode::sequential)
BDD_TABLE_CALLS(bdd_f64_epoch, double, mode::epoch)
BDD_TABLE_RAW_CALLS(bdd_q16_paper, mode::paper)
BDD_TABLE_RAW_CALLS(bdd_q16_sequential, mode::sequential)
BDD_TABLE_RAW_CALLS(bdd_q16_epoch, mode::epoch)

// The deepest single update() of the last stream: from the stack pointer at its call.
std::size_t deepest_update(void (*stream)()) {
  (void)stack_of(stream);
  return update_sp - lowest_written;
}

template <typename P>
void probe_table() {
  report(P::name, "init", stack_of(&P::init));
  expect(sink == BDD_OK, P::name, "init");
  report(P::name, "configure_from_double", stack_of(&P::configure));
  expect(sink == BDD_OK, P::name, "configure_from_double");
  report(P::name, "update", deepest_update(&P::update));
  expect(P::breached_now(), P::name, "an alarm from the spoofed samples");
  report(P::name, "configuration", stack_of(&P::configuration));
  expect(sink == BDD_OK, P::name, "configuration");
  report(P::name, "breached", stack_of(&P::breached));
  report(P::name, "alarm", stack_of(&P::alarm));
  report(P::name, "check", stack_of(&P::check));
  report(P::name, "samples", stack_of(&P::samples));
  report(P::name, "rejections", stack_of(&P::rejections));
  report(P::name, "snapshot_size", stack_of(&P::snapshot_size));
  report(P::name, "save", stack_of(&P::save));
  expect(sink == BDD_SNAPSHOT_OK, P::name, "save");
  report(P::name, "restore", stack_of(&P::restore));
  expect(sink == BDD_SNAPSHOT_OK, P::name, "restore");
  report(P::name, "reset", stack_of(&P::reset));
}
template <typename P, typename Raw>
void probe_table_raw() {
  probe_table<P>();
  report(P::name, "configure_from_raw", stack_of(&Raw::configure_raw));
  expect(sink == BDD_OK, P::name, "configure_from_raw");
  (void)stack_of(&P::update);
  report(P::name, "alarm_raw", stack_of(&Raw::alarm_raw));
  report(P::name, "check_raw", stack_of(&Raw::check_raw));
  report(P::name, "init_borrowed", stack_of(&Raw::init_borrowed));
  expect(sink == BDD_OK, P::name, "init_borrowed");
}

// ---- the deviation families: F_update(d, cell, deviation) ------------------------------------------
#define BDD_DEVIATION_CALLS(F, R, M)                                                                               \
  struct F##_probe {                                                                                               \
    static constexpr const char* name = #F;                                                                        \
    static void init() { sink = F##_init(deviation_monitor, cells, sizeof buffer); }                               \
    static void configure() { sink = F##_configure_from_double(deviation_monitor, 5.0, samples_for<M>, nullptr); } \
    static void configure_reference() {                                                                            \
      sink = F##_configure_with_reference_from_double(deviation_monitor, reference, 5.0, samples_for<M>, nullptr); \
    }                                                                                                              \
    static void update() {                                                                                         \
      lcg = 12345;                                                                                                 \
      for (unsigned k = 0; k < stream_samples; ++k) {                                                              \
        const std::size_t cell = below(cells);                                                                     \
        const double d = k < stream_samples / 4 * 3 ? static_cast<double>(below(5)) - 2.0 : 50.0;                  \
        const std::size_t bad = k % 64 == 63 ? cells : 0;                                                          \
        update_sp = stack_pointer();                                                                               \
        sink = F##_update(deviation_monitor, cell + bad, value_of<R>(d));                                          \
      }                                                                                                            \
    }                                                                                                              \
    static void configuration() { sink = F##_configuration(deviation_monitor); }                                   \
    static void breached() { sink = F##_breached(deviation_monitor); }                                             \
    static void alarm() {                                                                                          \
      bdd_deviation_alarm a;                                                                                       \
      sink = F##_alarm(deviation_monitor, &a) + a.raised;                                                          \
    }                                                                                                              \
    static void check() {                                                                                          \
      bdd_deviation_verdict v;                                                                                     \
      sink = F##_check(deviation_monitor, &v) + v.breach;                                                          \
    }                                                                                                              \
    static void samples() { sink = static_cast<long>(F##_samples(deviation_monitor)); }                            \
    static void rejections() { sink = static_cast<long>(F##_rejections(deviation_monitor, BDD_BAD_STATE)); }       \
    static void snapshot_size() { sink = static_cast<long>(F##_snapshot_size(deviation_monitor)); }                \
    static void save() { sink = F##_save(deviation_monitor, snapshot, sizeof snapshot); }                          \
    static void restore() { sink = F##_restore(deviation_monitor, snapshot, sizeof snapshot); }                    \
    static void reset() { sink = F##_reset(deviation_monitor); }                                                   \
    static bool breached_now() { return F##_breached(deviation_monitor); }                                         \
    /* a clean run for calibration, in a detector of its own */                                                    \
    static bool clean_run() {                                                                                      \
      if (F##_init(clean_monitor, cells, sizeof clean_buffer) != BDD_OK) return false;                             \
      if (F##_configure_from_double(clean_monitor, 1000.0, samples_for<M>, nullptr) != BDD_OK) return false;       \
      for (unsigned k = 0; k < stream_samples; ++k) {                                                              \
        if (F##_update(clean_monitor, k % cells, value_of<R>(static_cast<double>(k % 5) - 2.0)) != BDD_OK) {       \
          return false;                                                                                            \
        }                                                                                                          \
      }                                                                                                            \
      return true;                                                                                                 \
    }                                                                                                              \
  };
#define BDD_DEVIATION_CALIBRATE(F)                                                        \
  struct F##_calibrate_probe {                                                            \
    static void calibrate() {                                                             \
      double bound = 0.0;                                                                 \
      sink = F##_calibrate(clean_monitor, &calibration, reference, &bound) + (bound > 0); \
    }                                                                                     \
  };

BDD_DEVIATION_CALLS(bdd_dev_q16_paper, std::int32_t, mode::paper)
BDD_DEVIATION_CALLS(bdd_dev_q16_sequential, std::int32_t, mode::sequential)
BDD_DEVIATION_CALLS(bdd_dev_q16_epoch, std::int32_t, mode::epoch)
BDD_DEVIATION_CALLS(bdd_dev_f32_paper, float, mode::paper)
BDD_DEVIATION_CALLS(bdd_dev_f32_sequential, float, mode::sequential)
BDD_DEVIATION_CALLS(bdd_dev_f32_epoch, float, mode::epoch)
BDD_DEVIATION_CALLS(bdd_dev_f64_paper, double, mode::paper)
BDD_DEVIATION_CALLS(bdd_dev_f64_sequential, double, mode::sequential)
BDD_DEVIATION_CALLS(bdd_dev_f64_epoch, double, mode::epoch)
BDD_DEVIATION_CALIBRATE(bdd_dev_q16_paper)
BDD_DEVIATION_CALIBRATE(bdd_dev_q16_sequential)
BDD_DEVIATION_CALIBRATE(bdd_dev_f32_paper)
BDD_DEVIATION_CALIBRATE(bdd_dev_f32_sequential)
BDD_DEVIATION_CALIBRATE(bdd_dev_f64_paper)
BDD_DEVIATION_CALIBRATE(bdd_dev_f64_sequential)

template <typename P>
void probe_deviation() {
  report(P::name, "init", stack_of(&P::init));
  expect(sink == BDD_OK, P::name, "init");
  report(P::name, "configure_from_double", stack_of(&P::configure));
  expect(sink == BDD_OK, P::name, "configure_from_double");
  report(P::name, "configure_with_reference_from_double", stack_of(&P::configure_reference));
  expect(sink == BDD_OK, P::name, "configure_with_reference_from_double");
  report(P::name, "update", deepest_update(&P::update));
  expect(P::breached_now(), P::name, "an alarm from the spoofed samples");
  report(P::name, "configuration", stack_of(&P::configuration));
  expect(sink == BDD_OK, P::name, "configuration");
  report(P::name, "breached", stack_of(&P::breached));
  report(P::name, "alarm", stack_of(&P::alarm));
  report(P::name, "check", stack_of(&P::check));
  report(P::name, "samples", stack_of(&P::samples));
  report(P::name, "rejections", stack_of(&P::rejections));
  report(P::name, "snapshot_size", stack_of(&P::snapshot_size));
  report(P::name, "save", stack_of(&P::save));
  expect(sink == BDD_SNAPSHOT_OK, P::name, "save");
  report(P::name, "restore", stack_of(&P::restore));
  expect(sink == BDD_SNAPSHOT_OK, P::name, "restore");
  report(P::name, "reset", stack_of(&P::reset));
}
template <typename P, typename C>
void probe_deviation_calibrated() {
  probe_deviation<P>();
  expect(P::clean_run(), P::name, "the clean run");
  report(P::name, "calibrate", stack_of(&C::calibrate));
  expect(sink == BDD_OK + 1, P::name, "calibrate");
}

}  // namespace

int main() {
  for (std::size_t i = 0; i < cells; ++i) {
    q_hat[i] = static_cast<double>((i * 7) % 20) / 4.0;
    q_raw[i] = static_cast<std::int32_t>(q_hat[i] * 65536.0);
    reference[i] = static_cast<double>(i % 3) - 1.0;
  }
  for (std::size_t x = 0; x < states; ++x) discounted_raw[x] = static_cast<std::int32_t>(x % 4) * 32768;

  probe_table_raw<bdd_q16_paper_probe, bdd_q16_paper_raw_probe>();
  probe_table_raw<bdd_q16_sequential_probe, bdd_q16_sequential_raw_probe>();
  probe_table_raw<bdd_q16_epoch_probe, bdd_q16_epoch_raw_probe>();
  probe_table<bdd_f32_paper_probe>();
  probe_table<bdd_f32_sequential_probe>();
  probe_table<bdd_f32_epoch_probe>();
  probe_table<bdd_f64_paper_probe>();
  probe_table<bdd_f64_sequential_probe>();
  probe_table<bdd_f64_epoch_probe>();
  probe_deviation_calibrated<bdd_dev_q16_paper_probe, bdd_dev_q16_paper_calibrate_probe>();
  probe_deviation_calibrated<bdd_dev_q16_sequential_probe, bdd_dev_q16_sequential_calibrate_probe>();
  probe_deviation<bdd_dev_q16_epoch_probe>();
  probe_deviation_calibrated<bdd_dev_f32_paper_probe, bdd_dev_f32_paper_calibrate_probe>();
  probe_deviation_calibrated<bdd_dev_f32_sequential_probe, bdd_dev_f32_sequential_calibrate_probe>();
  probe_deviation<bdd_dev_f32_epoch_probe>();
  probe_deviation_calibrated<bdd_dev_f64_paper_probe, bdd_dev_f64_paper_calibrate_probe>();
  probe_deviation_calibrated<bdd_dev_f64_sequential_probe, bdd_dev_f64_sequential_calibrate_probe>();
  probe_deviation<bdd_dev_f64_epoch_probe>();

  bdd_semihost_write(all_ok ? "c stack probe done\n" : "c stack probe FAILED\n");
  return all_ok ? 0 : 1;
}
