// SPDX-License-Identifier: MIT
// bdd/sim/roc.hpp -- how BDD trades detection against false alarms, against two classical residual
// detectors run on the very same streams: ROC curves, their areas, and the delay at a set rate.
//
// Every detector is reduced to a score per stream, the smallest threshold at which it would stay
// silent on it; the ROC is then exact in the scores (no threshold grid) and its area is the
// Mann-Whitney probability that an attacked stream scores above a clean one.
//   BDD, paper mode:  the verdict's max |D/T| over (1 + gamma) epsilon_bar at t_c (one run; the
//                     detector breaches at scale k of epsilon_bar exactly when the score is above k).
//   BDD, sequential and epoch: the scale k of the threshold xi + r(T) (epsilon_bar and sigma times
//                     k) above which the library's detector raises no alarm on the stream, found by
//                     bisection over library runs (an alarm at one scale implies one at every
//                     smaller scale).
//   CUSUM, pooled:    the peak of the two-sided CUSUM of the TD error d = Q-hat(x,u) - r -
//                     gamma V-hat(x') over all cells, with reference value k = 0, xi / 2 or xi =
//                     (1 + gamma) epsilon_bar (the drift a secure plant may show, as BDD tolerates it).
//   CUSUM, per cell:  the same test kept per cell; the score is the largest peak of any cell.
// The baselines live here, in the harness: they are the comparison, not the product.
#ifndef BDD_SIM_ROC_HPP
#define BDD_SIM_ROC_HPP

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bdd/sim/experiment.hpp"
#include "bdd/sim/montecarlo.hpp"

namespace bdd::sim {

/// The TD error of every transition of a stream: Q-hat(x,u) - r - gamma max_u' Q-hat(x',u').
std::vector<double> td_errors(const recorded_stream& stream, const std::vector<double>& q_hat, std::size_t actions,
                              double gamma);

/// A two-sided CUSUM with reference value `reference`: S+ = max(0, S+ + d - k), S- = max(0, S- - d - k),
/// one pair for all cells (pooled) or one per cell. The peak of max(S+, S-) over the stream, and the
/// first sample (from 1) at which it exceeds `alarm_level` (0: never).
struct cusum_run {
  double peak = 0;
  std::uint64_t alarm_sample = 0;
};
cusum_run run_cusum(const recorded_stream& stream, const std::vector<double>& td, std::size_t cells,
                    std::size_t actions, bool per_cell, double reference, double alarm_level);

/// One point of an ROC: the detector alarming on the streams that score at least `threshold`.
struct roc_point {
  double threshold = 0;
  double p_false_alarm = 0, p_detect = 0;
  interval false_alarm, detect;  ///< 95% Wilson intervals
};
/// The empirical ROC of two score samples: (0, 0), one point per distinct score from the highest
/// down, (1, 1).
std::vector<roc_point> roc_curve(const std::vector<double>& clean, const std::vector<double>& attacked);
/// The area under it: P(attacked score > clean score) + P(equal) / 2.
double roc_area(const std::vector<double>& clean, const std::vector<double>& attacked);
/// The smallest threshold t with at most floor(rate * n) clean scores above it: an alarm on a score
/// above t then has an empirical false-alarm rate of at most `rate`.
double threshold_for_rate(std::vector<double> clean, double rate);

/// One trial's clean and attacked streams at a grid point, recorded as run_trial walks them (its
/// agent, adversary and generators), and what a replay of them needs.
struct recorded_trial {
  detection_request request;  ///< the clean run's (config's mode, the trial's epsilon_bar)
  std::vector<double> q_hat;
  double sigma = 0;  ///< the sequential test's, as run_detection derives it when the config gives none
  double xi = 0;     ///< the per-cell bound (1 + gamma) epsilon_bar, the CUSUMs' reference value
  std::shared_ptr<const plant> spoof;
  recorded_stream clean, attacked;
  std::vector<double> clean_td, attacked_td;  ///< td_errors of each
};
recorded_trial record_trial(const experiment_config& config, const plant& truth, const optimal_values& optimum,
                            std::uint64_t trial);

/// The CUSUMs at three reference values k: 0, xi / 2 and xi (pooled_cusum and cell_cusum are k = xi).
/// k = xi tolerates the drift a secure plant may show, as BDD does; it also handicaps the pooled test
/// (xi is about a third of the TD error's spread), which k = 0 and xi / 2 do not.
enum class roc_detector {
  paper,
  sequential,
  epoch,
  pooled_cusum,
  cell_cusum,
  pooled_cusum_k0,
  pooled_cusum_k_half,
  cell_cusum_k0,
  cell_cusum_k_half
};
inline constexpr roc_detector roc_detectors[] = {
    roc_detector::paper,           roc_detector::sequential,          roc_detector::epoch,
    roc_detector::pooled_cusum_k0, roc_detector::pooled_cusum_k_half, roc_detector::pooled_cusum,
    roc_detector::cell_cusum_k0,   roc_detector::cell_cusum_k_half,   roc_detector::cell_cusum};
const char* to_string(roc_detector d);
/// Whether d is a CUSUM, whether it keeps one per cell, and its reference value as a multiple of xi.
bool is_cusum(roc_detector d);
bool is_cell_cusum(roc_detector d);
double cusum_reference_in_xi(roc_detector d);

/// The range a BDD scale is searched in, and the bisection's steps (its resolution: 2^(-steps) of
/// the range's log2 width, 20 / 2^14 = 0.0012 in log2 at these values).
inline constexpr double roc_scale_min = 0x1p-10, roc_scale_max = 0x1p10;
inline constexpr int roc_bisection_steps = 14;

/// The streams the ROC and min_samples studies score: the heatmap's trials at one grid point, each
/// trial's clean and attacked run recorded once and read in double.
/// The most steps a recorded stream of the ROC and min_samples studies may have: a trial in flight
/// holds its clean and attacked streams (24 bytes a transition) and their TD errors (8 bytes), 64
/// bytes a step, so each thread holds up to 512 MiB (1 GiB while a vector grows) at this limit.
inline constexpr std::uint64_t max_recorded_steps = 8000000;

struct point_streams {
  experiment_config base;  ///< one grid point: agent and adversary episodes, t_c, the attack
  std::uint64_t trials = 200;
  unsigned threads = 0;  ///< 0: all cores
};

struct roc_request : point_streams {
  double false_alarm_rate = 0.05;  ///< the rate each detector's operating point is set for
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
};

struct roc_result {
  roc_detector detector{};
  std::vector<double> clean, attacked;  ///< the score of each trial's streams
  std::vector<roc_point> curve;
  double auc = 0;
  /// The operating point for request.false_alarm_rate, measured by running the detector at that
  /// threshold (for BDD: epsilon_bar times it) on every trial's streams again.
  double threshold = 0;
  std::uint64_t false_alarms = 0;  ///< clean streams that alarm
  std::uint64_t detections = 0;    ///< attacked streams that alarm at or after the first attacked sample
  std::uint64_t early_alarms = 0;  ///< attacked streams that alarm before it
  std::vector<double> delays;      ///< per detection: alarm sample - first attacked + 1 (paper: t_c's)
};
struct roc_study {
  std::uint64_t trials = 0;
  double mean_epsilon_bar = 0;
  std::vector<roc_result> detectors;  ///< in roc_detectors order
};
/// Trial t's streams are those of run_trial's trial t at the point: its agent, adversary, clean and
/// attacked generators, so paper mode's scores above 1 are the heatmap's detections and false alarms
/// there. Results do not depend on the thread count.
roc_study run_roc(const roc_request& request);

/// How min_samples (the latch's first test) trades false alarms against detection: for each value,
/// the share of clean and attacked streams on which the latched alarm fires by t_c, in paper and in
/// sequential mode, on the streams run_roc reads (base's mode is not read: both modes run).
struct min_samples_request : point_streams {
  std::vector<std::uint64_t> min_samples;  ///< each at least 1
};
struct min_samples_row {
  detection_mode mode{};
  std::uint64_t min_samples = 0;
  std::uint64_t trials = 0, false_alarms = 0, detections = 0;  ///< latched alarms on clean / attacked streams
};
std::vector<min_samples_row> run_min_samples(const min_samples_request& request);

}  // namespace bdd::sim

#endif  // BDD_SIM_ROC_HPP
