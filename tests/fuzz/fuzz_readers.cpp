// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_readers.cpp -- libFuzzer target: every reader of bdd::sim (Q-tables,
// trajectories, shard files and their merge, MDP files). Asserted: a reader never crashes or throws;
// a refusal says why, starting with the file's name, in at most a few hundred printable bytes
// whatever the file holds; what it accepts satisfies the format's invariants (finite Q-hat in a full
// rectangle, indices inside the table, no more detections or false alarms than trials, a merge that
// is a grid, probabilities that sum to 1) and survives a round trip through its writer unchanged.
#include <algorithm>
#include <bdd/sim/io.hpp>
#include <bdd/sim/mdp_file.hpp>
#include <bdd/sim/montecarlo.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

namespace {

const std::string name = "fuzz.csv";

bool same_number(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void q_tables(const std::string& text) {
  bdd::sim::q_table q;
  std::string error;
  if (!bdd::sim::parse_q_table(text, name, q, error)) {
    FUZZ_CHECK(error.rfind(name, 0) == 0);
    return;
  }
  FUZZ_CHECK(q.states > 0 && q.actions > 0 && q.values.size() == q.states * q.actions);
  for (double v : q.values) FUZZ_CHECK(std::isfinite(v));
  bdd::sim::q_table again;
  FUZZ_CHECK(bdd::sim::parse_q_table(bdd::sim::format_q_table(q), name, again, error));
  FUZZ_CHECK(again.states == q.states && again.actions == q.actions && again.values == q.values);
}

void trajectories(const std::string& text, std::size_t states, std::size_t actions) {
  std::vector<bdd::sim::transition_record> records;
  std::string error;
  if (!bdd::sim::parse_trajectory(text, name, states, actions, records, error)) {
    FUZZ_CHECK(error.rfind(name, 0) == 0);
    return;
  }
  for (const auto& t : records) FUZZ_CHECK(t.x < states && t.u < actions && t.x_next < states);
  std::vector<bdd::sim::transition_record> again;
  FUZZ_CHECK(bdd::sim::parse_trajectory(bdd::sim::format_trajectory(records), name, states, actions, again, error));
  FUZZ_CHECK(again.size() == records.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    FUZZ_CHECK(again[k].x == records[k].x && again[k].u == records[k].u && again[k].x_next == records[k].x_next);
    FUZZ_CHECK(same_number(again[k].r, records[k].r));
  }
}

void shards(const std::string& text) {
  std::vector<bdd::sim::point_result> points;
  std::string error;
  if (!bdd::sim::parse_points(text, name, points, error)) {
    FUZZ_CHECK(error.rfind(name, 0) == 0);
    return;
  }
  for (const auto& p : points) {
    FUZZ_CHECK(p.detections <= p.trials && p.false_alarms <= p.trials);
    FUZZ_CHECK(std::isfinite(p.sum_epsilon) && std::isfinite(p.sum_bound) && std::isfinite(p.sum_detection_delay));
  }
  std::vector<bdd::sim::point_result> again;
  FUZZ_CHECK(bdd::sim::parse_points(bdd::sim::format_points(points), name, again, error));
  FUZZ_CHECK(again.size() == points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    FUZZ_CHECK(again[k].agent_episodes == points[k].agent_episodes && again[k].trials == points[k].trials &&
               again[k].detections == points[k].detections && again[k].false_alarms == points[k].false_alarms);
    FUZZ_CHECK(again[k].sum_epsilon == points[k].sum_epsilon && again[k].sum_bound == points[k].sum_bound);
  }
  // the same rows as a shard file: its footer read back, and a file cut anywhere refused
  const bdd::sim::shard_identity id{points.size() % 3, 3, "0123abcd"};
  const std::string file = bdd::sim::format_shard(points, id);
  bdd::sim::shard_identity read;
  FUZZ_CHECK(bdd::sim::parse_shard(file, name, again, read, error));
  FUZZ_CHECK(again.size() == points.size() && read.index == id.index && read.count == 3 && read.run == id.run);
  const std::size_t cut = text.size() % file.size();
  FUZZ_CHECK(!bdd::sim::parse_shard(file.substr(0, cut), name, again, read, error));
  // and the fuzzed text itself, as a shard file: a refusal names the file
  if (!bdd::sim::parse_shard(text, name, again, read, error)) FUZZ_CHECK(error.rfind(name, 0) == 0);
}

// A refusal's message: the file's name first, then a short printable reason.
void check_message(const std::string& error, const std::string& file) {
  FUZZ_CHECK(error.rfind(file, 0) == 0);
  FUZZ_CHECK(error.size() < file.size() + 400);
  for (const char c : error) FUZZ_CHECK(static_cast<unsigned char>(c) >= 0x20 && c != 0x7F);
}

void mdp_files(const std::string& text) {
  const std::string file = "fuzz.mdp";
  bdd::sim::finite_mdp m;
  std::string error;
  if (!bdd::sim::parse_mdp(text, file, m, error)) {
    check_message(error, file);
    return;
  }
  FUZZ_CHECK(m.states > 0 && m.actions > 0 && m.gamma >= 0 && m.gamma < 1);
  const bdd::sim::transition_kernel& k = m.transition;
  FUZZ_CHECK(k.row_start.size() == m.states * m.actions + 1 && k.row_start.back() == k.next.size() &&
             k.probability.size() == k.next.size() && m.reward.size() == k.next.size() && k.uniform.empty());
  for (std::size_t c = 0; c < m.states * m.actions; ++c) {
    double sum = 0;
    FUZZ_CHECK(k.begin(c) < k.end(c));  // every pair lists a successor
    for (std::size_t i = k.begin(c); i < k.end(c); ++i) {
      FUZZ_CHECK(k.next[i] < m.states && (i == k.begin(c) || k.next[i - 1] < k.next[i]));  // ascending, once
      sum += k.probability[i];
    }
    FUZZ_CHECK(std::fabs(sum - 1.0) < 1e-6);
  }
  bdd::sim::finite_mdp again;
  FUZZ_CHECK(bdd::sim::parse_mdp(bdd::sim::format_mdp(m, "fuzz"), file, again, error));
  FUZZ_CHECK(again.states == m.states && again.actions == m.actions && again.gamma == m.gamma &&
             again.transition.row_start == k.row_start && again.transition.next == k.next &&
             again.transition.probability == k.probability && again.reward == m.reward &&
             again.absorbing == m.absorbing);
}

// Up to four shard files, separated by a 0x1E byte in the input, merged.
void merges(const std::string& text) {
  std::vector<std::vector<bdd::sim::point_result>> files;
  std::vector<bdd::sim::shard_identity> ids;
  std::vector<std::string> names;
  std::size_t start = 0;
  for (int k = 0; k < 4 && start <= text.size(); ++k) {
    const std::size_t end = std::min(text.find('\x1e', start), text.size());
    const std::string part = std::string(bdd::sim::shard_header) + "\n" + text.substr(start, end - start);
    start = end + 1;
    names.push_back("shard" + std::to_string(k) + ".csv");
    std::vector<bdd::sim::point_result> points;
    bdd::sim::shard_identity id;
    std::string error;
    if (!bdd::sim::parse_shard(part, names.back(), points, id, error)) {
      check_message(error, names.back());
      return;
    }
    FUZZ_CHECK(id.count >= 1 && id.count <= bdd::sim::max_shards && id.index < id.count);
    files.push_back(points);
    ids.push_back(id);
  }
  std::vector<bdd::sim::point_result> merged;
  std::string error;
  if (!bdd::sim::merge_shards(files, ids, names, merged, error)) {
    FUZZ_CHECK(!error.empty());
    return;
  }
  std::vector<std::size_t> agent, adversary;
  for (const auto& p : merged) {
    agent.push_back(p.agent_episodes);
    adversary.push_back(p.adversary_episodes);
    FUZZ_CHECK(p.detections <= p.trials && p.false_alarms <= p.trials);
  }
  std::sort(agent.begin(), agent.end());
  agent.erase(std::unique(agent.begin(), agent.end()), agent.end());
  std::sort(adversary.begin(), adversary.end());
  adversary.erase(std::unique(adversary.begin(), adversary.end()), adversary.end());
  FUZZ_CHECK(merged.size() == agent.size() * adversary.size());  // a grid
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 2, size - 2);
  switch (data[0] % 5) {
    case 3:
      mdp_files(data[1] % 2 ? "# bdd MDP v1\n" + text : text);
      break;
    case 4:
      merges(text);
      break;
    case 0:
      q_tables(text);
      break;
    case 1:
      trajectories(text, 1u + data[1] % 16, 1u + (data[1] >> 4));
      break;
    default:
      // the shard header starts the text, so that the fuzzer reaches the rows
      shards(data[1] % 2 ? std::string(bdd::sim::shard_header) + "\n" + text : text);
  }
  return 0;
}
