// SPDX-License-Identifier: MIT
#include "bdd/sim/montecarlo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "bdd/sim/parallel.hpp"

namespace bdd::sim {

const char* const shard_header =
    "agent_episodes,adversary_episodes,trials,detections,false_alarms,sum_epsilon,sum_phi_min,sum_bound,"
    "sum_false_alarm_time,sum_detection_delay";

interval wilson(std::uint64_t k, std::uint64_t n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  // At k = 0 (k = n) the bound is 0 (1) exactly; centre - half rounds to a few ulps beside it.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

std::vector<point_result> run_grid(const grid_request& rq) {
  const finite_mdp mdp = make_mdp(rq.base);
  const optimal_values optimum = value_iteration(mdp);
  std::vector<std::size_t> agent_axis = rq.agent_episodes, adversary_axis = rq.adversary_episodes;
  for (auto* axis : {&agent_axis, &adversary_axis}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  std::vector<point_result> points;  // agent-major, adversary ascending within an agent value
  for (std::size_t ia = 0; ia < agent_axis.size(); ++ia) {
    for (std::size_t ib = 0; ib < adversary_axis.size(); ++ib) {
      const std::size_t index = ia * adversary_axis.size() + ib;
      if (index % rq.shard_count != rq.shard_index) continue;
      point_result p;
      p.agent_episodes = agent_axis[ia];
      p.adversary_episodes = adversary_axis[ib];
      points.push_back(p);
    }
  }
  // One work item per trial index: the trial's agent is trained once, snapshotted at each agent
  // episode count, and each snapshot's adversary eavesdrops once, snapshotted at each adversary
  // episode count (see run_trial for why this equals running every point from scratch).
  struct slot {
    bool detected, false_alarm;
    double epsilon, phi_min, bound, false_alarm_time, detection_delay;
  };
  std::vector<slot> slots(points.size() * rq.trials);
  std::vector<std::size_t> agent_values;
  agent_values.reserve(points.size());
  for (const auto& p : points) agent_values.push_back(p.agent_episodes);
  std::sort(agent_values.begin(), agent_values.end());
  agent_values.erase(std::unique(agent_values.begin(), agent_values.end()), agent_values.end());
  const plant truth(mdp, rq.base.walk);
  const std::uint64_t total = points.size() * rq.trials;
  auto run_one_trial = [&](std::uint64_t t) {
    const experiment_config& c = rq.base;
    q_learner learner(truth, c.training_exploration, c.noise, agent_stream(c.seed, t));
    learner.record_history(c.epsilon_bar.type == epsilon_bar_policy::kind::bootstrap);
    for (std::size_t a : agent_values) {
      learner.train(a - learner.episodes());
      const std::vector<double>& q_hat = learner.q();
      const double epsilon = q_error(q_hat, optimum);
      const double epsilon_bar = epsilon_bar_for(c, learner, epsilon, t);
      detection_request rq_clean = make_request(c, truth, epsilon_bar);
      rng clean_rng(clean_stream(c.seed, a, t));
      const detection_outcome clean = run_detection(rq_clean, q_hat, clean_rng);
      const bool false_alarm = clean.breach;
      const double false_alarm_time = false_alarm ? static_cast<double>(clean.alarm_sample) : 0.0;
      eavesdropper spy(truth, q_hat, c.detection_exploration, adversary_stream(c.seed, a, t));
      for (std::size_t p = 0; p < points.size(); ++p) {  // points are sorted by adversary episodes within a
        if (points[p].agent_episodes != a) continue;
        const std::size_t b = points[p].adversary_episodes;
        spy.observe(b - spy.episodes());
        const transition_kernel p_hat = spy.p_hat();
        const plant spoof(mdp, c.walk, p_hat);
        detection_request rq_attack = rq_clean;
        rq_attack.spoof = &spoof;
        rq_attack.schedule = c.attack;
        rng attack_rng(attack_stream(c.seed, a, b, t));
        const detection_outcome attacked = run_detection(rq_attack, q_hat, attack_rng);
        const bool detected = attacked.breach;
        const double delay = detected && attacked.alarm_sample >= attacked.first_attacked && attacked.first_attacked > 0
                                 ? static_cast<double>(attacked.alarm_sample - attacked.first_attacked + 1)
                                 : 0.0;
        slots[p * rq.trials + t] = {detected,
                                    false_alarm,
                                    epsilon,
                                    value_drift(mdp, p_hat, optimum.v).phi_min,
                                    (1.0 + mdp.gamma) * epsilon_bar,
                                    false_alarm_time,
                                    delay};
      }
    }
  };
  parallel_for(rq.trials, rq.threads, run_one_trial, [&](std::uint64_t trials_done) {
    if (rq.progress) rq.progress(trials_done * points.size(), total);
  });
  // Sums in trial order: the same floating-point result whatever thread ran which block.
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (std::uint64_t t = 0; t < rq.trials; ++t) {
      const slot& s = slots[p * rq.trials + t];
      points[p].trials += 1;
      points[p].detections += s.detected ? 1u : 0u;
      points[p].false_alarms += s.false_alarm ? 1u : 0u;
      points[p].sum_epsilon += s.epsilon;
      points[p].sum_phi_min += s.phi_min;
      points[p].sum_bound += s.bound;
      points[p].sum_false_alarm_time += s.false_alarm_time;
      points[p].sum_detection_delay += s.detection_delay;
    }
  }
  return points;
}

std::string format_points(const std::vector<point_result>& points) {
  std::ostringstream out;
  out.precision(17);
  out << shard_header << "\n";
  for (const auto& p : points) {
    out << p.agent_episodes << ',' << p.adversary_episodes << ',' << p.trials << ',' << p.detections << ','
        << p.false_alarms << ',' << p.sum_epsilon << ',' << p.sum_phi_min << ',' << p.sum_bound << ','
        << p.sum_false_alarm_time << ',' << p.sum_detection_delay << '\n';
  }
  return out.str();
}

bool parse_points(const std::string& text, const std::string& name, std::vector<point_result>& out,
                  std::string& error) {
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  out.clear();
  const std::string header = shard_header;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (line != header) {
        error = name + ":1: not a bdd-sim shard file (expected the header '";
        error += header;
        error += "')";
        return false;
      }
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (cells.size() != 10) {
      error = name + ":" + std::to_string(number) + ": expected 10 columns, found " + std::to_string(cells.size());
      return false;
    }
    point_result p;
    try {
      std::size_t used = 0;
      auto integer = [&](const std::string& s) {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) throw std::invalid_argument(s);
        return std::stoull(s, &used);
      };
      auto real = [&](const std::string& s) {
        const double v = std::stod(s, &used);
        if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
        return v;
      };
      p.agent_episodes = integer(cells[0]);
      p.adversary_episodes = integer(cells[1]);
      p.trials = integer(cells[2]);
      p.detections = integer(cells[3]);
      p.false_alarms = integer(cells[4]);
      p.sum_epsilon = real(cells[5]);
      p.sum_phi_min = real(cells[6]);
      p.sum_bound = real(cells[7]);
      p.sum_false_alarm_time = real(cells[8]);
      p.sum_detection_delay = real(cells[9]);
    } catch (const std::exception&) {
      error = name + ":" + std::to_string(number) + ": a column is not a number";
      return false;
    }
    if (p.trials == 0) {
      error = name + ":" + std::to_string(number) + ": a point of no trials";
      return false;
    }
    if (p.detections > p.trials || p.false_alarms > p.trials) {
      error = name + ":" + std::to_string(number) + ": more detections or false alarms than trials";
      return false;
    }
    out.push_back(p);
  }
  if (number == 0) {
    error = name + ": empty file";
    return false;
  }
  return true;
}

std::vector<point_result> merge_points(const std::vector<std::vector<point_result>>& shards) {
  std::map<std::pair<std::size_t, std::size_t>, point_result> merged;
  for (const auto& shard : shards) {
    for (const auto& p : shard) {
      auto& m = merged[{p.agent_episodes, p.adversary_episodes}];
      m.agent_episodes = p.agent_episodes;
      m.adversary_episodes = p.adversary_episodes;
      m.trials += p.trials;
      m.detections += p.detections;
      m.false_alarms += p.false_alarms;
      m.sum_epsilon += p.sum_epsilon;
      m.sum_phi_min += p.sum_phi_min;
      m.sum_bound += p.sum_bound;
      m.sum_false_alarm_time += p.sum_false_alarm_time;
      m.sum_detection_delay += p.sum_detection_delay;
    }
  }
  std::vector<point_result> out;
  out.reserve(merged.size());
  for (auto& kv : merged) out.push_back(kv.second);
  return out;
}

std::string format_shard(const std::vector<point_result>& points, const shard_identity& id) {
  return format_points(points) + "# bdd-sim shard " + std::to_string(id.index) + "/" + std::to_string(id.count) +
         " rows=" + std::to_string(points.size()) + " run=" + id.run + "\n";
}

namespace {
// "I/N rows=R run=RUN": I, N, R plain decimal digits (no sign, blank or prefix; at most 18 digits,
// so that each fits), RUN 1 to 63 lower-case hexadecimal digits, and nothing after it.
bool parse_footer(const std::string& footer, std::uint64_t& index, std::uint64_t& count, std::uint64_t& rows,
                  std::string& run) {
  std::size_t at = 0;
  const auto number = [&](std::uint64_t& out) {
    const std::size_t start = at;
    out = 0;
    while (at < footer.size() && at - start < 18 && footer[at] >= '0' && footer[at] <= '9') {
      out = out * 10 + static_cast<std::uint64_t>(footer[at++] - '0');
    }
    return at > start && (at == footer.size() || footer[at] < '0' || footer[at] > '9');
  };
  const auto literal = [&](const char* text) {
    const std::size_t n = std::strlen(text);
    if (footer.compare(at, n, text) != 0) return false;
    at += n;
    return true;
  };
  if (!number(index) || !literal("/") || !number(count) || !literal(" rows=") || !number(rows) || !literal(" run=")) {
    return false;
  }
  run = footer.substr(at);
  return !run.empty() && run.size() <= 63 && run.find_first_not_of("0123456789abcdef") == std::string::npos;
}
}  // namespace

bool parse_shard(const std::string& text, const std::string& name, std::vector<point_result>& points,
                 shard_identity& id, std::string& error) {
  // the footer is the last line, and ends the file
  const std::string marker = "# bdd-sim shard ";
  const std::size_t at = text.rfind("\n" + marker);
  if (at == std::string::npos || text.back() != '\n') {
    error = name + ": no footer line '" + marker + "I/N rows=R run=RUN' at the end: cut short, or not a shard file";
    return false;
  }
  const std::string footer = text.substr(at + 1 + marker.size(), text.size() - at - 2 - marker.size());
  std::uint64_t index = 0, count = 0, rows = 0;
  std::string run;
  if (!parse_footer(footer, index, count, rows, run) || count == 0 || index >= count) {
    std::string quoted;  // printable ASCII only, at most 80 characters of the footer
    for (const char c : footer.substr(0, 80)) quoted += (c >= 0x20 && c < 0x7F) ? c : '?';
    error = name + ": a malformed footer '" + quoted + (footer.size() > 80 ? "...'" : "'");
    return false;
  }
  if (count > max_shards) {  // merge allocates per shard: a footer's number is not trusted beyond this
    error = name + ": the footer claims " + std::to_string(count) + " shards, more than " + std::to_string(max_shards) +
            " (the most heatmap --shard makes)";
    return false;
  }
  if (!parse_points(text.substr(0, at + 1), name, points, error)) return false;
  if (points.size() != rows) {
    error = name + ": " + std::to_string(points.size()) + " rows, but the footer says " + std::to_string(rows) +
            " (a damaged file)";
    return false;
  }
  id.index = static_cast<std::size_t>(index);
  id.count = static_cast<std::size_t>(count);
  id.run = run;
  return true;
}

bool merge_shards(const std::vector<std::vector<point_result>>& shards, const std::vector<shard_identity>& ids,
                  const std::vector<std::string>& names, std::vector<point_result>& out, std::string& error) {
  if (shards.empty() || shards.size() != ids.size() || ids.size() != names.size()) {
    error = "no shard files";
    return false;
  }
  const std::size_t count = ids[0].count;
  std::vector<std::size_t> seen(count, SIZE_MAX);
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> owner;  // point -> the file it came from
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k].run != ids[0].run || ids[k].count != count) {
      error = names[k] + " and " + names[0] + " are shards of different runs (their options or shard counts differ)";
      return false;
    }
    if (seen[ids[k].index] != SIZE_MAX) {
      error = names[k] + " and " + names[seen[ids[k].index]] + " are the same shard " + std::to_string(ids[k].index) +
              "/" + std::to_string(count);
      return false;
    }
    seen[ids[k].index] = k;
    for (const auto& p : shards[k]) {
      const auto [it, fresh] = owner.emplace(std::make_pair(p.agent_episodes, p.adversary_episodes), k);
      if (!fresh) {
        error = "point (" + std::to_string(p.agent_episodes) + ", " + std::to_string(p.adversary_episodes) +
                ") is in " + names[it->second] + " and in " + names[k];
        return false;
      }
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (seen[i] == SIZE_MAX) {
      error = "shard " + std::to_string(i) + "/" + std::to_string(count) + " is missing";
      return false;
    }
  }
  out = merge_points(shards);
  // A grid, or nothing: the figures draw every agent value against every adversary value, so a
  // scatter of n points would draw n^2 cells.
  std::vector<std::size_t> agent, adversary;
  grid_axes(out, agent, adversary);
  if (out.size() != agent.size() * adversary.size()) {  // the points are distinct: equal counts, a full grid
    error = "the shards' " + std::to_string(out.size()) + " points are not a grid (" + std::to_string(agent.size()) +
            " agent values x " + std::to_string(adversary.size()) + " adversary values would be " +
            std::to_string(agent.size() * adversary.size()) + " points): not one heatmap run's";
    out.clear();
    return false;
  }
  for (const auto& p : out) {
    if (!std::isfinite(p.sum_epsilon) || !std::isfinite(p.sum_phi_min) || !std::isfinite(p.sum_bound) ||
        !std::isfinite(p.sum_false_alarm_time) || !std::isfinite(p.sum_detection_delay)) {
      error = "point (" + std::to_string(p.agent_episodes) + ", " + std::to_string(p.adversary_episodes) +
              "): its sums overflow";
      return false;
    }
  }
  return true;
}

void grid_axes(const std::vector<point_result>& points, std::vector<std::size_t>& agent,
               std::vector<std::size_t>& adversary) {
  agent.clear();
  adversary.clear();
  for (const auto& p : points) {
    agent.push_back(p.agent_episodes);
    adversary.push_back(p.adversary_episodes);
  }
  for (auto* v : {&agent, &adversary}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
}

std::size_t point_index::key_hash::operator()(const std::pair<std::size_t, std::size_t>& k) const noexcept {
  return std::hash<std::size_t>{}(k.first * 0x9E3779B97F4A7C15ull ^ k.second);
}
point_index::point_index(const std::vector<point_result>& points) {
  at_.reserve(points.size());
  for (const auto& p : points) at_.emplace(std::make_pair(p.agent_episodes, p.adversary_episodes), &p);
}
const point_result* point_index::find(std::size_t agent_episodes, std::size_t adversary_episodes) const {
  const auto it = at_.find({agent_episodes, adversary_episodes});
  return it == at_.end() ? nullptr : it->second;
}

boundary_fit fit_boundary(const std::vector<point_result>& points, const std::vector<std::size_t>& agent_axis,
                          const std::vector<std::size_t>& adversary_axis, double level) {
  boundary_fit fit;
  const point_index index(points);
  auto find = [&](std::size_t a, std::size_t b) { return index.find(a, b); };
  for (std::size_t b : adversary_axis) {
    // first crossing from below `level` to at-or-above it along increasing agent episodes
    for (std::size_t i = 0; i + 1 < agent_axis.size(); ++i) {
      const point_result* lo = find(agent_axis[i], b);
      const point_result* hi = find(agent_axis[i + 1], b);
      if (!lo || !hi) continue;
      const double p0 = lo->p_detect(), p1 = hi->p_detect();
      if (p0 < level && p1 >= level) {
        const double f = (level - p0) / (p1 - p0);
        fit.adversary.push_back(static_cast<double>(b));
        fit.agent.push_back(static_cast<double>(agent_axis[i]) +
                            f * static_cast<double>(agent_axis[i + 1] - agent_axis[i]));
        break;
      }
    }
  }
  const std::size_t n = fit.agent.size();
  if (n < 3) return fit;  // a line through two points says nothing about linearity
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += fit.adversary[i];
    my += fit.agent[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (fit.adversary[i] - mx) * (fit.adversary[i] - mx);
    sxy += (fit.adversary[i] - mx) * (fit.agent[i] - my);
    syy += (fit.agent[i] - my) * (fit.agent[i] - my);
  }
  if (sxx == 0) return fit;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  fit.r_squared = syy == 0 ? 1.0 : (sxy * sxy) / (sxx * syy);
  fit.ok = true;
  return fit;
}

}  // namespace bdd::sim
