// SPDX-License-Identifier: MIT
#include "bdd/sim/roc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bdd/sim/enum_names.hpp"
#include "bdd/sim/parallel.hpp"

namespace bdd::sim {

std::vector<double> td_errors(const recorded_stream& stream, const std::vector<double>& q_hat, std::size_t actions,
                              double gamma) {
  const std::size_t states = actions ? q_hat.size() / actions : 0;
  std::vector<double> v_hat(states);
  for (std::size_t x = 0; x < states; ++x)
    v_hat[x] = *std::max_element(q_hat.begin() + static_cast<std::ptrdiff_t>(x * actions),
                                 q_hat.begin() + static_cast<std::ptrdiff_t>((x + 1) * actions));
  std::vector<double> td;
  td.reserve(stream.transitions.size());
  for (const observed_transition& o : stream.transitions)
    td.push_back(q_hat[o.x * actions + o.u] - o.r - gamma * v_hat[o.x_next]);
  return td;
}

cusum_run run_cusum(const recorded_stream& stream, const std::vector<double>& td, std::size_t cells,
                    std::size_t actions, bool per_cell, double reference, double alarm_level) {
  std::vector<double> up(per_cell ? cells : 1, 0.0), down(up.size(), 0.0);
  cusum_run out;
  for (std::size_t t = 0; t < td.size(); ++t) {
    const observed_transition& o = stream.transitions[t];
    const std::size_t c = per_cell ? o.x * actions + o.u : 0;
    up[c] = std::max(0.0, up[c] + td[t] - reference);
    down[c] = std::max(0.0, down[c] - td[t] - reference);
    const double s = std::max(up[c], down[c]);  // only this pair moved: the peak is over the updates
    out.peak = std::max(out.peak, s);
    if (out.alarm_sample == 0 && s > alarm_level) out.alarm_sample = t + 1;
  }
  return out;
}

std::vector<roc_point> roc_curve(const std::vector<double>& clean, const std::vector<double>& attacked) {
  std::vector<double> c = clean, a = attacked, levels = clean;
  levels.insert(levels.end(), attacked.begin(), attacked.end());
  std::sort(c.begin(), c.end());
  std::sort(a.begin(), a.end());
  std::sort(levels.begin(), levels.end(), std::greater<>());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  const auto at_least = [](const std::vector<double>& sorted, double t) {
    return static_cast<std::uint64_t>(sorted.end() - std::lower_bound(sorted.begin(), sorted.end(), t));
  };
  const auto point = [&](double threshold, std::uint64_t fa, std::uint64_t det) {
    roc_point p;
    p.threshold = threshold;
    p.p_false_alarm = c.empty() ? 0.0 : static_cast<double>(fa) / static_cast<double>(c.size());
    p.p_detect = a.empty() ? 0.0 : static_cast<double>(det) / static_cast<double>(a.size());
    p.false_alarm = wilson(fa, c.size());
    p.detect = wilson(det, a.size());
    return p;
  };
  std::vector<roc_point> out;
  out.push_back(point(std::numeric_limits<double>::infinity(), 0, 0));
  for (const double t : levels) out.push_back(point(t, at_least(c, t), at_least(a, t)));
  if (out.back().p_false_alarm < 1.0 || out.back().p_detect < 1.0)
    out.push_back(point(-std::numeric_limits<double>::infinity(), c.size(), a.size()));
  return out;
}

double roc_area(const std::vector<double>& clean, const std::vector<double>& attacked) {
  if (clean.empty() || attacked.empty()) return 0.5;
  std::vector<double> c = clean;
  std::sort(c.begin(), c.end());
  double wins = 0;  // in halves, exact: counts below 2^53
  for (const double s : attacked) {
    const auto below = std::lower_bound(c.begin(), c.end(), s) - c.begin();
    const auto equal = std::upper_bound(c.begin(), c.end(), s) - c.begin() - below;
    wins += 2.0 * static_cast<double>(below) + static_cast<double>(equal);
  }
  return wins / (2.0 * static_cast<double>(c.size()) * static_cast<double>(attacked.size()));
}

double threshold_for_rate(std::vector<double> clean, double rate) {
  if (clean.empty()) return 0.0;
  std::sort(clean.begin(), clean.end(), std::greater<>());
  const auto allowed = static_cast<std::size_t>(std::floor(rate * static_cast<double>(clean.size())));
  // The (allowed + 1)-th largest: the `allowed` above it may alarm, it and those below may not.
  return clean[std::min(allowed, clean.size() - 1)];
}

constexpr enum_name<roc_detector> roc_detector_names[] = {{roc_detector::paper, "bdd_paper"},
                                                          {roc_detector::sequential, "bdd_sequential"},
                                                          {roc_detector::epoch, "bdd_epoch"},
                                                          {roc_detector::pooled_cusum, "cusum_pooled"},
                                                          {roc_detector::cell_cusum, "cusum_per_cell"},
                                                          {roc_detector::pooled_cusum_k0, "cusum_pooled_k0"},
                                                          {roc_detector::pooled_cusum_k_half, "cusum_pooled_k_half"},
                                                          {roc_detector::cell_cusum_k0, "cusum_per_cell_k0"},
                                                          {roc_detector::cell_cusum_k_half, "cusum_per_cell_k_half"}};
const char* to_string(roc_detector d) { return name_in(roc_detector_names, d); }
bool is_cell_cusum(roc_detector d) {
  return d == roc_detector::cell_cusum || d == roc_detector::cell_cusum_k0 || d == roc_detector::cell_cusum_k_half;
}
bool is_cusum(roc_detector d) {
  return is_cell_cusum(d) || d == roc_detector::pooled_cusum || d == roc_detector::pooled_cusum_k0 ||
         d == roc_detector::pooled_cusum_k_half;
}
double cusum_reference_in_xi(roc_detector d) {
  if (d == roc_detector::pooled_cusum_k0 || d == roc_detector::cell_cusum_k0) return 0.0;
  if (d == roc_detector::pooled_cusum_k_half || d == roc_detector::cell_cusum_k_half) return 0.5;
  return 1.0;
}

recorded_trial record_trial(const experiment_config& c, const plant& truth, const optimal_values& opt,
                            std::uint64_t t) {
  trial_setup setup = prepare_trial(c, truth, opt, t);
  recorded_trial s;
  s.q_hat = setup.learner.q();
  s.request = make_request(c, truth, setup.epsilon_bar);
  s.sigma = c.sequential.sigma > 0 ? c.sequential.sigma : sigma_bound(*truth.mdp, s.q_hat);
  s.xi = (1.0 + truth.mdp->gamma) * setup.epsilon_bar;
  s.spoof = std::make_shared<const plant>(std::move(setup.spoof));
  rng clean_rng(clean_stream(c.seed, c.agent_episodes, t));
  rng attack_rng(attack_stream(c.seed, c.agent_episodes, c.adversary_episodes, t));
  s.clean = record_stream(s.request, s.q_hat, clean_rng);
  detection_request attacked = s.request;
  attacked.spoof = s.spoof.get();
  attacked.schedule = c.attack;
  s.attacked = record_stream(attacked, s.q_hat, attack_rng);
  const std::size_t actions = truth.mdp->actions;
  s.clean_td = td_errors(s.clean, s.q_hat, actions, truth.mdp->gamma);
  s.attacked_td = td_errors(s.attacked, s.q_hat, actions, truth.mdp->gamma);
  return s;
}

namespace {

detection_mode mode_of(roc_detector d) {
  return d == roc_detector::sequential ? detection_mode::sequential
         : d == roc_detector::epoch    ? detection_mode::epoch
                                       : detection_mode::paper;
}

// A BDD detector of mode `mode` with its threshold scaled by `scale`, on one stream: epsilon_bar
// times it and, in sequential and epoch mode, sigma too (r(T) is proportional to sigma), so that every
// cell's threshold xi + r(T) is `scale` times the design's. Scaling xi alone would leave the radius
// as a floor no scale goes below.
detection_outcome bdd_at(const recorded_trial& s, detection_mode mode, double scale, const recorded_stream& stream) {
  detection_request rq = s.request;
  rq.mode = mode;
  rq.epsilon_bar = s.request.epsilon_bar * scale;
  rq.sequential.sigma = s.sigma * scale;
  return replay_detection(rq, s.q_hat, stream);
}

// The scale above which a sequential or epoch detector stays silent on the stream: the upper end of
// the bisection's last bracket (silent there, by a library run).
double bdd_scale_score(const recorded_trial& s, detection_mode mode, const recorded_stream& stream) {
  double lo = std::log2(roc_scale_min), hi = std::log2(roc_scale_max);
  if (bdd_at(s, mode, roc_scale_max, stream).breach) return roc_scale_max;
  if (!bdd_at(s, mode, roc_scale_min, stream).breach) return roc_scale_min;
  for (int k = 0; k < roc_bisection_steps; ++k) {
    const double mid = (lo + hi) / 2;
    (bdd_at(s, mode, std::exp2(mid), stream).breach ? lo : hi) = mid;
  }
  return std::exp2(hi);
}

struct stream_verdict {
  bool alarm = false;
  std::uint64_t alarm_sample = 0;  // when it fired (paper mode: t_c)
};

double score(roc_detector d, const recorded_trial& s, bool attacked) {
  const recorded_stream& stream = attacked ? s.attacked : s.clean;
  const std::vector<double>& td = attacked ? s.attacked_td : s.clean_td;
  const std::size_t actions = s.request.truth->mdp->actions, cells = s.q_hat.size();
  switch (d) {
    case roc_detector::paper: {
      const detection_outcome o = bdd_at(s, detection_mode::paper, 1.0, stream);
      return o.bound > 0 ? o.max_abs_mean / o.bound : 0.0;
    }
    case roc_detector::sequential:
    case roc_detector::epoch:
      return bdd_scale_score(s, mode_of(d), stream);
    default:
      return run_cusum(stream, td, cells, actions, is_cell_cusum(d), cusum_reference_in_xi(d) * s.xi,
                       std::numeric_limits<double>::infinity())
          .peak;
  }
}

stream_verdict verdict_at(roc_detector d, const recorded_trial& s, bool attacked, double threshold) {
  const recorded_stream& stream = attacked ? s.attacked : s.clean;
  stream_verdict v;
  if (is_cusum(d)) {
    const std::vector<double>& td = attacked ? s.attacked_td : s.clean_td;
    const cusum_run r = run_cusum(stream, td, s.q_hat.size(), s.request.truth->mdp->actions, is_cell_cusum(d),
                                  cusum_reference_in_xi(d) * s.xi, threshold);
    v.alarm = r.alarm_sample != 0;
    v.alarm_sample = r.alarm_sample;
    return v;
  }
  // Paper mode's score is a quotient of the verdict's: the stream that sets the threshold scores it
  // exactly, and the library's own rounding of (1 + gamma) * k * epsilon_bar may put it either side.
  // The scale is raised by 2^-30 of itself (far above that rounding, far below any score's gap) so
  // that it is on the silent side, as its score says. Sequential and epoch scores are scales at which
  // a library run was silent: used as they are.
  const double scale = d == roc_detector::paper ? threshold * (1.0 + 0x1p-30) : threshold;
  const detection_outcome o = bdd_at(s, mode_of(d), scale, stream);
  v.alarm = o.breach;
  v.alarm_sample = d == roc_detector::paper ? stream.transitions.size() : o.alarm_sample;
  return v;
}

}  // namespace

roc_study run_roc(const roc_request& rq) {
  if (rq.base.arith != arithmetic::f64) throw std::invalid_argument("run_roc: the streams are read in double");
  if (!(rq.false_alarm_rate >= 0.0 && rq.false_alarm_rate < 1.0))
    throw std::invalid_argument("run_roc: the false-alarm rate is in [0, 1)");
  const finite_mdp mdp = make_mdp(rq.base);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, rq.base.walk);
  constexpr std::size_t kinds = std::size(roc_detectors);
  struct slot {
    double clean[kinds], attacked[kinds];
    double epsilon_bar;
  };
  std::vector<slot> slots(rq.trials);
  // Two passes over the trials (the scores, then the operating points), each recording every
  // trial's streams again: they are a function of the trial, and keeping them all would cost memory.
  const auto each_trial = [&](std::uint64_t pass, const auto& per_trial) {
    parallel_for(
        rq.trials, rq.threads, [&](std::uint64_t t) { per_trial(t, record_trial(rq.base, truth, opt, t)); },
        [&](std::uint64_t done) {
          if (rq.progress) rq.progress(pass * rq.trials + done, 2 * rq.trials);
        });
  };
  each_trial(0, [&](std::uint64_t t, const recorded_trial& s) {
    slots[t].epsilon_bar = s.request.epsilon_bar;
    for (std::size_t k = 0; k < kinds; ++k) {
      slots[t].clean[k] = score(roc_detectors[k], s, false);
      slots[t].attacked[k] = score(roc_detectors[k], s, true);
    }
  });
  roc_study out;
  out.trials = rq.trials;
  for (const slot& s : slots) out.mean_epsilon_bar += s.epsilon_bar;
  if (rq.trials) out.mean_epsilon_bar /= static_cast<double>(rq.trials);
  out.detectors.resize(kinds);
  for (std::size_t k = 0; k < kinds; ++k) {
    roc_result& r = out.detectors[k];
    r.detector = roc_detectors[k];
    for (const slot& s : slots) {
      r.clean.push_back(s.clean[k]);
      r.attacked.push_back(s.attacked[k]);
    }
    r.curve = roc_curve(r.clean, r.attacked);
    r.auc = roc_area(r.clean, r.attacked);
    r.threshold = threshold_for_rate(r.clean, rq.false_alarm_rate);
  }
  // The operating points, measured: every detector run again at its threshold on the same streams.
  struct measured {
    stream_verdict clean[kinds], attacked[kinds];
    std::uint64_t first_attacked;
  };
  std::vector<measured> runs(rq.trials);
  each_trial(1, [&](std::uint64_t t, const recorded_trial& s) {
    runs[t].first_attacked = s.attacked.first_attacked;
    for (std::size_t k = 0; k < kinds; ++k) {
      runs[t].clean[k] = verdict_at(roc_detectors[k], s, false, out.detectors[k].threshold);
      runs[t].attacked[k] = verdict_at(roc_detectors[k], s, true, out.detectors[k].threshold);
    }
  });
  for (std::size_t k = 0; k < kinds; ++k) {
    roc_result& r = out.detectors[k];
    for (const measured& m : runs) {
      r.false_alarms += m.clean[k].alarm ? 1u : 0u;
      const stream_verdict& v = m.attacked[k];
      if (!v.alarm) continue;
      if (m.first_attacked > 0 && v.alarm_sample >= m.first_attacked) {
        ++r.detections;
        r.delays.push_back(static_cast<double>(v.alarm_sample - m.first_attacked + 1));
      } else {
        ++r.early_alarms;
      }
    }
  }
  return out;
}

std::vector<min_samples_row> run_min_samples(const min_samples_request& rq) {
  if (rq.base.arith != arithmetic::f64) throw std::invalid_argument("run_min_samples: the streams are read in double");
  for (const std::uint64_t m : rq.min_samples) {
    if (m == 0) throw std::invalid_argument("run_min_samples: min_samples starts at 1");
  }
  const finite_mdp mdp = make_mdp(rq.base);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, rq.base.walk);
  constexpr detection_mode modes[] = {detection_mode::paper, detection_mode::sequential};
  const std::size_t per_trial = std::size(modes) * rq.min_samples.size();
  // Per trial and (mode, min_samples): whether the latched alarm fired on the clean, the attacked stream.
  std::vector<std::uint8_t> clean(rq.trials * per_trial), attacked(rq.trials * per_trial);
  parallel_for(
      rq.trials, rq.threads,
      [&](std::uint64_t t) {
        const recorded_trial s = record_trial(rq.base, truth, opt, t);
        for (std::size_t j = 0; j < per_trial; ++j) {
          detection_request r = s.request;
          r.mode = modes[j / rq.min_samples.size()];
          r.min_samples = rq.min_samples[j % rq.min_samples.size()];
          clean[t * per_trial + j] = replay_detection(r, s.q_hat, s.clean).latched ? 1 : 0;
          attacked[t * per_trial + j] = replay_detection(r, s.q_hat, s.attacked).latched ? 1 : 0;
        }
      },
      [](std::uint64_t) {});
  std::vector<min_samples_row> out(per_trial);
  for (std::size_t j = 0; j < per_trial; ++j) {
    out[j].mode = modes[j / rq.min_samples.size()];
    out[j].min_samples = rq.min_samples[j % rq.min_samples.size()];
    out[j].trials = rq.trials;
    for (std::uint64_t t = 0; t < rq.trials; ++t) {
      out[j].false_alarms += clean[t * per_trial + j];
      out[j].detections += attacked[t * per_trial + j];
    }
  }
  return out;
}

}  // namespace bdd::sim
