// SPDX-License-Identifier: MIT
// bdd/sim/attack.cpp -- when the adversary spoofs feedback: synchronous, asynchronous and intermittent schedules.
#include <algorithm>
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/sample_distribution.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/text_fields.hpp"

namespace bdd::sim {

bool attack_schedule::attacked(std::uint64_t t) const {
  switch (type) {
    case kind::none:
      return false;
    case kind::synchronous:
      return true;
    case kind::asynchronous:
      return t >= lag;
    case kind::intermittent:
      return (t % period) < on_steps();
  }
  return false;
}
std::uint64_t attack_schedule::on_steps() const {
  return static_cast<std::uint64_t>(std::llround(fraction * static_cast<double>(period)));
}
void attack_schedule::cursor::change() {
  constexpr std::uint64_t forever = ~std::uint64_t{0};
  segment_start_ += current_length_;  // the segment just used up
  for (;;) {
    std::uint64_t length = forever;
    switch (s_->type) {
      case kind::none:
        attacked_ = false;
        break;
      case kind::synchronous:
        attacked_ = true;
        break;
      case kind::asynchronous:  // off for lag steps, then on
        attacked_ = segments_ > 0;
        if (!attacked_) length = s_->lag;
        break;
      case kind::intermittent: {  // on for on_ steps, off for the rest of the period, again and again
        const std::uint64_t on = on_ < s_->period ? on_ : s_->period;
        attacked_ = segments_ % 2 == 0;
        length = attacked_ ? on : s_->period - on;
        break;
      }
    }
    ++segments_;
    if (length == 0) continue;  // an empty segment: the state changes again at once (period > 0)
    until_change_ = current_length_ = length;
    if (attacked_ && first_attacked_ == 0) first_attacked_ = segment_start_ + 1;
    return;
  }
}

double attack_schedule::attack_fraction(std::uint64_t steps) const {
  std::uint64_t n = 0;
  cursor walk(*this);
  for (std::uint64_t t = 0; t < steps; ++t) n += walk.next() ? 1u : 0u;
  return steps == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(steps);
}
std::string attack_schedule::describe() const {
  switch (type) {
    case kind::none:
      return "none";
    case kind::synchronous:
      return "sync";
    case kind::asynchronous:
      return "async:" + std::to_string(lag);
    case kind::intermittent:
      return "intermittent:" + std::to_string(fraction) + ":" + std::to_string(period);
  }
  return "?";
}
bool parse_attack(const std::string& text, attack_schedule& out, std::string& error) {
  using kind = attack_schedule::kind;
  using text_fields::parse_count, text_fields::parse_number, text_fields::spec_args;
  constexpr auto lag = [](const spec_args& a, attack_schedule& s) { return parse_count(a[0], s.lag); };
  constexpr auto share = [](const spec_args& a, attack_schedule& s) {
    return parse_number(a[0], s.fraction) && s.fraction >= 0.0 && s.fraction <= 1.0 &&
           (a.size() == 1 || (parse_count(a[1], s.period) && s.period > 0));
  };
  return text_fields::parse_spec<attack_schedule>(
      "--attack", text,
      {{"none", kind::none},
       {"sync", kind::synchronous},
       {"async", kind::asynchronous, 1, 1, lag},
       {"intermittent", kind::intermittent, 1, 2, share}},
      "expected none, sync, async:LAG or intermittent:NU[:PERIOD] with 0 <= NU <= 1", out, error);
}

}  // namespace bdd::sim
