// SPDX-License-Identifier: MIT
// bdd/sim/montecarlo.hpp -- the Monte Carlo grid of agent x adversary learning times.
#ifndef BDD_SIM_MONTECARLO_HPP
#define BDD_SIM_MONTECARLO_HPP

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bdd/sim/experiment.hpp"

namespace bdd::sim {

/// A 95% Wilson score interval for k successes in n trials.
struct interval {
  double low = 0, high = 0;
};
interval wilson(std::uint64_t successes, std::uint64_t trials, double z = 1.959963984540054);

/// The totals of one grid point. Sums, not means, so that shards merge by adding.
struct point_result {
  std::size_t agent_episodes = 0, adversary_episodes = 0;
  std::uint64_t trials = 0, detections = 0, false_alarms = 0;
  double sum_epsilon = 0, sum_phi_min = 0, sum_bound = 0;
  /// Sequential metrics: the sum of the alarm times of the false alarms (their mean is the average
  /// run length to a false alarm among runs that had one; the other trials - false_alarms are
  /// censored at t_c), and the sum over detections of the delay from the first attacked transition.
  double sum_false_alarm_time = 0, sum_detection_delay = 0;
  double p_detect() const { return trials ? static_cast<double>(detections) / static_cast<double>(trials) : 0.0; }
  double p_false_alarm() const {
    return trials ? static_cast<double>(false_alarms) / static_cast<double>(trials) : 0.0;
  }
};

struct grid_request {
  experiment_config base;  // agent/adversary episodes are overwritten per point
  std::vector<std::size_t> agent_episodes, adversary_episodes;
  std::uint64_t trials = 1000;
  unsigned threads = 0;                                                   ///< 0: all cores
  std::size_t shard_index = 0, shard_count = 1;                           ///< run points p with p % count == index
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;  ///< called from worker threads, serialised
};

/// Runs the grid on a work queue. Trial t of point (a, b) uses the stream derive_seed(seed, a, b, t),
/// so results do not depend on the thread count, the shard, or the other points of the grid.
std::vector<point_result> run_grid(const grid_request& request);

/// Shard files: CSV with this header, one point per row; merge adds points with the same coordinates.
extern const char* const shard_header;
std::string format_points(const std::vector<point_result>& points);
/// Parses what format_points wrote. On a malformed file returns false and says where and why.
bool parse_points(const std::string& text, const std::string& name, std::vector<point_result>& out, std::string& error);
std::vector<point_result> merge_points(const std::vector<std::vector<point_result>>& shards);

/// The most shards a run may be split into (heatmap --shard I/N, and a shard file's footer).
inline constexpr std::size_t max_shards = 1000000;

/// The points of a grid by their coordinates, for lookups in O(1) (expected): what drawing and the
/// boundary fit need of a set of points, linear in its size.
class point_index {
 public:
  explicit point_index(const std::vector<point_result>& points);
  /// The point at (agent_episodes, adversary_episodes), or nullptr.
  const point_result* find(std::size_t agent_episodes, std::size_t adversary_episodes) const;

 private:
  struct key_hash {
    std::size_t operator()(const std::pair<std::size_t, std::size_t>& k) const noexcept;
  };
  std::unordered_map<std::pair<std::size_t, std::size_t>, const point_result*, key_hash> at_;
};

/// The distinct agent and adversary episode counts of a set of points, each sorted: a grid's axes.
void grid_axes(const std::vector<point_result>& points, std::vector<std::size_t>& agent,
               std::vector<std::size_t>& adversary);

/// Which shard of which run a shard file holds. `run` identifies the run's options (a hash of them):
/// only shards of one run may be merged.
struct shard_identity {
  std::size_t index = 0, count = 1;
  std::string run;
};
/// A shard file: the rows (format_points) and a last line "# bdd-sim shard I/N rows=R run=RUN", which
/// makes a truncated file, a shard given twice and a mix of runs detectable.
std::string format_shard(const std::vector<point_result>& points, const shard_identity& id);
bool parse_shard(const std::string& text, const std::string& name, std::vector<point_result>& points,
                 shard_identity& id, std::string& error);
/// Adds one run's complete set of shards: the same run and count in every file, every index once, no
/// point twice, sums that stay finite, and points that form a grid (every agent value with every
/// adversary value: what the figures draw). False with a message naming the files otherwise.
bool merge_shards(const std::vector<std::vector<point_result>>& shards, const std::vector<shard_identity>& ids,
                  const std::vector<std::string>& names, std::vector<point_result>& out, std::string& error);

/// Where P(detect) crosses 0.5 along the agent axis, per adversary row, and the line
/// t_a = slope * t_b + intercept fitted through those crossings by least squares.
struct boundary_fit {
  std::vector<double> adversary, agent;  // the crossings found
  double slope = 0, intercept = 0, r_squared = 0;
  bool ok = false;  ///< at least three crossings
};
boundary_fit fit_boundary(const std::vector<point_result>& points, const std::vector<std::size_t>& agent_axis,
                          const std::vector<std::size_t>& adversary_axis, double level = 0.5);

}  // namespace bdd::sim

#endif  // BDD_SIM_MONTECARLO_HPP
