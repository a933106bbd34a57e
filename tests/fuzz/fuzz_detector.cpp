// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_detector.cpp -- libFuzzer target: bdd::detector in every Value type, both
// threshold policies and three shapes, driven by configure (from double, or for fixed point from raw
// tables) / update / check / reset from the input.
// Asserted, not only survived:
//  * a refused configuration leaves the detector unconfigured (or as it was) and refusing samples;
//  * update() returns the status an independent reading of its contract predicts, and a refused
//    sample changes nothing but its refusal count (+1, saturating);
//  * breached() == "check() said breach at some t_c >= min_samples" (checked after every sample);
//  * fixed point: each cell's D equals an exact int64 reference, its mean the reference rounded to
//    nearest (ties away from zero), and check()'s breach the exact integer decision;
//  * float and double: each cell's D is within the numeric contract's error bound of a long-double
//    reference;
//  * a bdd::deviation_detector of S * A cells configured alike (bound, min_samples, options), fed the
//    tabular detector's own deviations d = Q-hat - r - gamma * V-hat at cell x * A + u, gives the same
//    status, latch and record after every sample and the same check() -- until a d does not fit
//    Value (fixed point forms up to 3 * max), which it refuses.
#include <bdd/detector.hpp>
#include <bdd/deviation_detector.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "fuzz_input.hpp"

namespace {

using bdd::status;

template <typename Value>
Value value_from(fuzz::input& in) {
  if constexpr (bdd::is_fixed_v<Value>) {
    if (in.byte() % 4 == 0) return Value::from_raw(static_cast<typename Value::storage_type>(in.bits(4)));  // any raw
    return Value(in.real());
  } else {
    return static_cast<Value>(in.real());
  }
}

template <typename Value, typename Threshold, std::size_t S, std::size_t A>
class harness {
  using D = bdd::detector<S, A, Value, Threshold>;
  using traits = bdd::numeric_traits<Value>;
  static constexpr std::size_t cells = S * A;

 public:
  void run(fuzz::input& in) {
    configure(in);
    while (!in.empty()) {
      const std::uint8_t op = in.byte() % 16;
      if (op < 13) {
        update(in);
      } else if (op < 15) {
        check_against_reference();
      } else {
        d_.reset();
        twin_.reset();
        FUZZ_CHECK(d_.samples() == 0 && d_.rejected() == 0 && d_.breached() == !d_.configured());  // fail closed
        clear_references();
        twin_apart_ = false;
      }
    }
    check_against_reference();
  }

 private:
  void configure(fuzz::input& in) {
    double q[S][A];
    for (auto& row : q) {
      for (double& e : row) e = in.real();
    }
    const double gamma = in.byte() % 2 ? in.real() : static_cast<double>(in.byte()) / 255.0;
    const double epsilon_bar = in.real();
    const std::uint8_t warm = in.byte();
    const std::uint64_t min_samples = warm < 200 ? warm % 50 : in.bits(8);
    typename Threshold::options options{};
    if constexpr (!Threshold::prunes) {
      if (in.byte() % 2) options.alpha = in.real();
      if (in.byte() % 2) options.sigma = in.real();
      if (in.byte() % 2) options.rho_samples = in.real();
    }
    status s;
    if constexpr (bdd::is_fixed_v<Value>) {
      if (in.byte() % 4 == 0) {  // the exported raw tables, any bit patterns
        using raw = typename Value::storage_type;
        raw q_raw[S][A], discounted_raw[S];
        for (auto& row : q_raw) {
          for (raw& e : row) e = static_cast<raw>(in.bits(sizeof(raw)));
        }
        for (raw& e : discounted_raw) e = static_cast<raw>(in.bits(sizeof(raw)));
        const auto bound_raw = static_cast<raw>(in.bits(sizeof(raw)));
        s = d_.configure_from_raw(q_raw, discounted_raw, bound_raw, min_samples, options);
      } else {
        s = d_.configure_from_double(q, gamma, epsilon_bar, min_samples, options);
      }
    } else {
      s = d_.configure_from_double(q, gamma, epsilon_bar, min_samples, options);
    }
    FUZZ_CHECK(d_.configuration() == s);
    FUZZ_CHECK(d_.configured() == (s == status::ok));
    if (s == status::ok) FUZZ_CHECK(twin_.configure(d_.bound(), min_samples, options) == status::ok);
    FUZZ_CHECK(twin_.configured() == d_.configured() && twin_.breached() == d_.breached());
    if (s != status::ok) {
      // an unconfigured detector refuses every sample, and that changes nothing but the count
      FUZZ_CHECK(d_.update(0, 0, Value(0), 0) == status::not_configured);
      FUZZ_CHECK(d_.samples() == 0 && d_.rejections(status::not_configured) == 1 && d_.check().breach &&
                 d_.breached());  // fail closed
    }
    // A second, refused configuration changes nothing.
    if (s == status::ok && in.byte() % 8 == 0) {
      const Value bound = d_.bound();
      FUZZ_CHECK(d_.configure_from_double(q, 2.0, epsilon_bar, min_samples, options) == status::bad_gamma);
      FUZZ_CHECK(d_.configuration() == status::ok && d_.configured() && d_.bound() == bound);
    }
  }

  status expected_status(std::size_t x, std::size_t u, Value r, std::size_t x_next) const {
    if (x >= S) return status::bad_state;
    if (u >= A) return status::bad_action;
    if (x_next >= S) return status::bad_next_state;
    if constexpr (bdd::is_fixed_v<Value>) {
      if (r.is_nan()) return status::reward_not_finite;
      if (r.raw() <= -Value::raw_max || r.raw() >= Value::raw_max) return status::reward_out_of_range;
    } else {
      if (!std::isfinite(r)) return status::reward_not_finite;
      if (!(std::fabs(r) < static_cast<Value>(0x1p64))) return status::reward_out_of_range;
    }
    if (!d_.configured()) return status::not_configured;
    if (d_.visits(x, u) >= D::max_visits) return status::count_saturated;
    return status::ok;
  }

  void update(fuzz::input& in) {
    const std::size_t x = in.index(S), u = in.index(A), x_next = in.index(S);
    const Value r = value_from<Value>(in);
    const status want = expected_status(x, u, r, x_next);
    const std::uint64_t t_before = d_.samples();
    const std::uint32_t refusals_before = d_.rejections(want);
    const bool breached_before = d_.breached();
    const auto record_before = d_.alarm();
    const std::uint64_t alarm_before = record_before.sample;
    const status got = d_.update(x, u, r, x_next);
    FUZZ_CHECK(got == want);
    feed_twin(x, u, r, x_next, got);
    if (got != status::ok) {
      FUZZ_CHECK(d_.samples() == t_before);
      FUZZ_CHECK(d_.breached() == breached_before && d_.alarm().sample == alarm_before);
      FUZZ_CHECK(d_.rejections(got) == (refusals_before == UINT32_MAX ? UINT32_MAX : refusals_before + 1));
      return;
    }
    const std::size_t i = x * A + u;
    FUZZ_CHECK(d_.samples() == t_before + 1);
    FUZZ_CHECK(d_.visits(x, u) == visits_[i] + 1);
    ++visits_[i];
    ++samples_;
    if constexpr (bdd::is_fixed_v<Value>) {
      exact_[i] += std::int64_t{d_.q_hat(x, u).raw()} - r.raw() - d_.discounted_value(x_next).raw();
    } else {
      const long double q = d_.q_hat(x, u), gv = d_.discounted_value(x_next), lr = r;
      approx_[i] += q - lr - gv;
      magnitude_[i] += std::fabs(q) + std::fabs(lr) + std::fabs(gv);
    }
    // The latch equals check() after every sample from min_samples on.
    const auto v = d_.check();
    if (d_.samples() >= d_.min_samples() && v.breach) ever_breached_ = true;
    FUZZ_CHECK(d_.breached() == ever_breached_);
    if (d_.breached() && !breached_before) {
      // The record names check()'s cell: at the first alarm the breaching cell of the largest mean
      // (the warm-up's end may find many; an armed test only the cell it updated).
      const auto a = d_.alarm();
      FUZZ_CHECK(a.sample == d_.samples());
      FUZZ_CHECK(a.x == v.x && a.u == v.u && a.sign == v.sign);
      FUZZ_CHECK(traits::to_double(a.statistic) == traits::to_double(v.statistic));
    }
    if (breached_before) {  // frozen at the first alarm, while its record is completed and after
      const auto a = d_.alarm();
      FUZZ_CHECK(a.sample == alarm_before && a.x == record_before.x && a.u == record_before.u);
      FUZZ_CHECK(traits::to_double(a.statistic) == traits::to_double(record_before.statistic));
    }
  }

  // The deviation detector on the same sample, as the tabular detector forms its d.
  void feed_twin(std::size_t x, std::size_t u, Value r, std::size_t x_next, status tabular) {
    if (twin_apart_) return;
    if (x >= S || x_next >= S) return;  // the tabular detector's own refusals: no cell, no d
    const std::size_t cell = u < A ? x * A + u : cells;
    Value d = r;
    if (u < A && !traits::is_nan(r)) {
      if constexpr (bdd::is_fixed_v<Value>) {
        const std::int64_t raw =
            std::int64_t{d_.q_hat(x, u).raw()} - r.raw() - std::int64_t{d_.discounted_value(x_next).raw()};
        if (!(raw > -std::int64_t{Value::raw_max} && raw < Value::raw_max) || tabular == status::reward_out_of_range) {
          twin_apart_ = true;  // a d, or an r, this arithmetic's deviation detector does not take
          return;
        }
        d = Value::from_raw(static_cast<typename Value::storage_type>(raw));
      } else {
        if (tabular == status::reward_out_of_range || tabular == status::reward_not_finite) {
          twin_apart_ = true;  // the d of an r out of range may still be in range (or the reverse)
          return;
        }
        d = (d_.q_hat(x, u) - r) - d_.discounted_value(x_next);
        if (!(std::fabs(d) < static_cast<Value>(0x1p64))) {
          twin_apart_ = true;
          return;
        }
      }
    }
    FUZZ_CHECK(twin_.update(cell, d) == tabular);
    FUZZ_CHECK(twin_.breached() == d_.breached() && twin_.samples() == d_.samples());
    const auto a = d_.alarm();
    const auto b = twin_.alarm();
    FUZZ_CHECK(a.raised == b.raised);
    if (a.raised) {
      FUZZ_CHECK(a.sample == b.sample && a.x * A + a.u == b.cell && a.sign == b.sign);
      FUZZ_CHECK(same(a.statistic, b.statistic) && same(a.threshold, b.threshold));
    }
  }
  // The same value: fixed point bit for bit; floating point equal, or both NaN (a NaN threshold: no
  // alarm possible at that count). A zero statistic may differ in its sign: the tabular detector's D
  // is -0 where Q-hat(x,u) - r is -0 (Q-hat -0), the deviation detector's mu - d is +0 there.
  static bool same(Value a, Value b) {
    if constexpr (bdd::is_fixed_v<Value>) {
      return a.raw() == b.raw();
    } else {
      return a == b || (std::isnan(a) && std::isnan(b));
    }
  }

  void check_against_reference() const {
    FUZZ_CHECK(d_.samples() == samples_);
    const auto v = d_.check();
    if (!twin_apart_) {
      const auto w = twin_.check();
      FUZZ_CHECK(v.breach == w.breach && v.cells_kept == w.cells_kept && v.sign == w.sign);
      FUZZ_CHECK((v.x == bdd::no_cell ? bdd::no_cell : v.x * A + v.u) == w.cell);
      FUZZ_CHECK(same(v.statistic, w.statistic) && same(v.threshold, w.threshold));
    }
    FUZZ_CHECK(v.samples == samples_);
    bool breach = false;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < cells; ++i) {
      const std::size_t x = i / A, u = i % A;
      FUZZ_CHECK(d_.visits(x, u) == visits_[i]);
      if (visits_[i] == 0) {
        FUZZ_CHECK(traits::is_nan(d_.mean(x, u)));
        continue;
      }
      const bool is_kept = Threshold::prunes ? 2u * cells * std::uint64_t{visits_[i]} > samples_ : true;
      FUZZ_CHECK(d_.pruned(x, u) == !is_kept);
      kept += is_kept;
      if constexpr (bdd::is_fixed_v<Value>) {
        // D exactly; its mean rounded to nearest, ties away from zero, saturated
        FUZZ_CHECK(d_.sum_as_double(x, u) == static_cast<double>(exact_[i]) / 65536.0 ||
                   std::fabs(static_cast<double>(exact_[i])) > 0x1p53);
        // ties away from zero, in integers: q = floor(|D| / T), one more if the remainder is half T or more
        const std::uint64_t abs_d =
            exact_[i] < 0 ? 0 - static_cast<std::uint64_t>(exact_[i]) : static_cast<std::uint64_t>(exact_[i]);
        std::uint64_t quotient = abs_d / visits_[i];
        if (2 * (abs_d - quotient * visits_[i]) >= visits_[i]) ++quotient;
        const auto top = static_cast<std::uint64_t>(Value::raw_max);
        const auto rounded = static_cast<std::int64_t>(quotient > top ? top : quotient);
        FUZZ_CHECK(d_.mean(x, u).raw() == (exact_[i] < 0 ? -rounded : rounded));
        const Value thr = d_.threshold_policy().threshold(visits_[i], d_.bound());
        if (is_kept && !thr.is_nan()) {
          __extension__ typedef unsigned __int128 u128;
          breach = breach || abs_d > static_cast<u128>(thr.raw()) * visits_[i];
        }
      } else {
        const long double u_round = std::numeric_limits<Value>::epsilon() / 2;
        const long double n = std::is_same_v<Value, float> ? 6 : visits_[i] + 4;  // Kahan float; plain double
        const long double tolerance =
            n * u_round * magnitude_[i] + 8.0L * visits_[i] * std::numeric_limits<Value>::denorm_min();  // subnormals
        FUZZ_CHECK(std::fabs(static_cast<long double>(d_.sum_as_double(x, u)) - approx_[i]) <= tolerance);
      }
    }
    FUZZ_CHECK(v.cells_kept == kept);
    if constexpr (bdd::is_fixed_v<Value>) FUZZ_CHECK(v.breach == (breach || !d_.configured()));  // fail closed
  }

  void clear_references() {
    for (std::size_t i = 0; i < cells; ++i) {
      exact_[i] = 0;
      approx_[i] = magnitude_[i] = 0;
      visits_[i] = 0;
    }
    samples_ = 0;
    ever_breached_ = false;
  }

  D d_;
  bdd::deviation_detector<cells, Value, Threshold> twin_;
  bool twin_apart_ = false;            // a sample the twin could not be given: the comparison stops
  std::int64_t exact_[cells] = {};     // fixed point: the sum of d in raw units, exactly
  long double approx_[cells] = {};     // floating: the sum of d
  long double magnitude_[cells] = {};  // floating: the sum of |q| + |r| + |gamma V|, for the error bound
  std::uint32_t visits_[cells] = {};
  std::uint64_t samples_ = 0;
  bool ever_breached_ = false;
};

template <typename Value, typename Threshold>
void by_shape(fuzz::input& in, std::uint8_t shape) {
  switch (shape % 3) {
    case 0:
      harness<Value, Threshold, 1, 1>{}.run(in);
      break;
    case 1:
      harness<Value, Threshold, 3, 2>{}.run(in);
      break;
    default:
      harness<Value, Threshold, 5, 3>{}.run(in);
  }
}

template <typename Value>
void by_mode(fuzz::input& in, std::uint8_t selector) {
  if (selector & 1) {
    by_shape<Value, bdd::sequential_threshold<Value>>(in, static_cast<std::uint8_t>(selector >> 1));
  } else {
    by_shape<Value, bdd::paper_threshold<Value>>(in, static_cast<std::uint8_t>(selector >> 1));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  const std::uint8_t selector = in.byte();
  switch (selector % 3) {
    case 0:
      by_mode<bdd::q16_16>(in, static_cast<std::uint8_t>(selector / 3));
      break;
    case 1:
      by_mode<float>(in, static_cast<std::uint8_t>(selector / 3));
      break;
    default:
      by_mode<double>(in, static_cast<std::uint8_t>(selector / 3));
  }
  return 0;
}
