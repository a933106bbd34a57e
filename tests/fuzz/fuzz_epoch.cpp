// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_epoch.cpp -- libFuzzer target: bdd::epoch_detector in every Value type. Asserted:
// a refused configuration or sample changes nothing but the refusal count; the window schedule
// (bank 1 restarts at W, then one bank every W samples: 2 + floor(t / W) windows started); each
// bank covers at most 2W samples; the alarm is latched and its record frozen at the first alarm,
// at the sample it fired; the verdict's sample count is the older bank's.
#include <bdd/epoch_detector.hpp>
#include <cmath>
#include <cstdint>

#include "fuzz_input.hpp"

namespace {

using bdd::status;

template <typename Value>
void run(fuzz::input& in) {
  double q[3][2];
  for (auto& row : q) {
    for (double& e : row) e = in.real();
  }
  const double gamma = static_cast<double>(in.byte()) / 255.0;
  const double epsilon_bar = in.byte() % 4 == 0 ? in.real() : static_cast<double>(in.byte()) / 16.0;
  const std::uint64_t window = in.byte() % 8 == 0 ? in.bits(8) : 1u + in.byte() % 64;
  bdd::sequential_options options;
  if (in.byte() % 2) options.alpha = in.real();
  if (in.byte() % 2) options.sigma = in.real();
  if (in.byte() % 4 == 0) options.rho_samples = in.real();
  bdd::epoch_detector<3, 2, Value> d;
  const status s = d.configure_from_double(q, gamma, epsilon_bar, window, options);
  if (s != status::ok) {
    FUZZ_CHECK(d.update(0, 0, Value(0), 0) == status::not_configured);
    FUZZ_CHECK(d.samples() == 0 && d.breached());  // fail closed while unconfigured
    return;
  }
  FUZZ_CHECK(d.windows_started() == 2 && d.epoch_length() == window);
  std::uint64_t t = 0;
  bool raised = false;
  bdd::epoch_alarm_record<Value> first{};
  while (!in.empty()) {
    const std::size_t x = in.index(3), u = in.index(2), x_next = in.index(3);
    const Value r =
        in.byte() % 8 == 0 ? Value(in.real()) : Value(static_cast<double>(static_cast<std::int8_t>(in.byte())));
    const bool valid = x < 3 && u < 2 && x_next < 3 && bdd::numeric_traits<Value>::accepts(r);
    const std::uint32_t refused_before =
        d.rejections(status::bad_state) + d.rejections(status::bad_action) + d.rejections(status::bad_next_state) +
        d.rejections(status::reward_not_finite) + d.rejections(status::reward_out_of_range);
    const status got = d.update(x, u, r, x_next);
    FUZZ_CHECK((got == status::ok) == valid);
    if (!valid) {
      FUZZ_CHECK(d.samples() == t);
      const std::uint32_t refused_after =
          d.rejections(status::bad_state) + d.rejections(status::bad_action) + d.rejections(status::bad_next_state) +
          d.rejections(status::reward_not_finite) + d.rejections(status::reward_out_of_range);
      FUZZ_CHECK(refused_after == refused_before + 1);
      continue;
    }
    ++t;
    FUZZ_CHECK(d.samples() == t);
    FUZZ_CHECK(d.windows_started() == 2 + t / window);
    FUZZ_CHECK(d.bank_samples(0) <= 2 * window && d.bank_samples(1) <= 2 * window);
    // the bank restarted last holds t mod W samples, the other W more (both t before the first restart)
    FUZZ_CHECK(d.bank_samples(0) + d.bank_samples(1) == (t < window ? 2 * t : 2 * (t % window) + window));
    FUZZ_CHECK(d.check().samples == (d.bank_samples(0) >= d.bank_samples(1) ? d.bank_samples(0) : d.bank_samples(1)));
    if (d.breached() && !raised) {
      raised = true;
      first = d.alarm();
      FUZZ_CHECK(first.sample == t && first.window >= 1 && first.window <= d.windows_started());
    }
    FUZZ_CHECK(d.breached() == raised);
    if (raised) FUZZ_CHECK(d.alarm().sample == first.sample && d.alarm().window == first.window);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  switch (in.byte() % 3) {
    case 0:
      run<bdd::q16_16>(in);
      break;
    case 1:
      run<float>(in);
      break;
    default:
      run<double>(in);
  }
  return 0;
}
