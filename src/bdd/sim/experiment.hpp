// SPDX-License-Identifier: MIT
// bdd/sim/experiment.hpp -- the paper's MITM experiment: a Q-learning agent, an adversary that
// learns P-hat by Algorithm 2, attacks (synchronous, asynchronous, intermittent), and the very
// bdd::detector that firmware runs, fed every observed transition.
#ifndef BDD_SIM_EXPERIMENT_HPP
#define BDD_SIM_EXPERIMENT_HPP

#include <bdd/sample_distribution.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bdd/sim/alias.hpp"
#include "bdd/sim/detection_mode.hpp"
#include "bdd/sim/mdp.hpp"
#include "bdd/sim/rng.hpp"

namespace bdd::sim {

struct sequential_settings {
  double alpha = 0.05;
  double sigma = 0.0;  ///< <= 0: derived from the reward range and Q-hat (see sigma_bound)
  double rho_samples = 64.0;
  std::uint64_t epoch_length = 0;  ///< W for the epoch mode; 0: t_c / 10
};

/// A sub-Gaussian scale every cell's TD error satisfies without knowing the model: d lies in an
/// interval of width (r_max - r_min) + gamma (V-hat_max - V-hat_min), and a variable bounded in an
/// interval of width w is sub-Gaussian with scale w / 2 (Hoeffding).
double sigma_bound(const finite_mdp& mdp, const std::vector<double>& q_hat);

/// When the adversary feeds spoofed transitions, during a detection run of t_c steps.
struct attack_schedule {
  enum class kind { none, synchronous, asynchronous, intermittent } type = kind::synchronous;
  std::uint64_t lag = 0;                 ///< asynchronous: clean steps before the attack starts (t_L)
  double fraction = 1.0;                 ///< intermittent: nu, the share of attacked steps
  std::uint64_t period = 100;            ///< intermittent: the first round(nu*period) steps of every period
  bool attacked(std::uint64_t t) const;  // t from 0
  std::uint64_t on_steps() const;        // intermittent: attacked steps at the start of every period
  /// Walks the schedule one step at a time without a division: next() == attacked(t) for t = 0, 1, ...
  /// Walks the schedule step by step: next() says whether the next step is attacked, as attacked(t)
  /// does for t = 0, 1, 2, ... It counts down to the schedule's next change of state, so the
  /// detection loop pays a decrement and a predictable branch per step, not a switch on the kind.
  class cursor {
   public:
    explicit cursor(const attack_schedule& s) : s_(&s), on_(s.on_steps()) {}
    bool next() {
      const bool attacked = current().attacked;
      take(1);
      return attacked;
    }
    /// The next step's state and how many steps from there on share it (at least 1; the last
    /// segment never ends), so a loop can run them without asking per step.
    struct run {
      std::uint64_t steps;
      bool attacked;
    };
    run current() {
      if (until_change_ == 0) change();
      return {until_change_, attacked_};
    }
    /// Hands out the next n steps, all of them in current() (n <= current().steps).
    void take(std::uint64_t n) { until_change_ -= n; }
    /// The index (from 1) of the first attacked step handed out so far; 0 if none yet.
    std::uint64_t first_attacked() const { return first_attacked_; }

   private:
    void change();  // enters the next segment of constant state that has at least one step
    const attack_schedule* s_;
    std::uint64_t on_;
    std::uint64_t until_change_ = 0;  // steps left in the current segment
    std::uint64_t current_length_ = 0;
    std::uint64_t segment_start_ = 0;  // steps before the current segment
    std::uint64_t segments_ = 0;       // segments entered so far
    std::uint64_t first_attacked_ = 0;
    bool attacked_ = false;
  };
  double attack_fraction(std::uint64_t steps) const;  // the realised nu over a run
  std::string describe() const;
};
/// "none", "sync", "async:LAG", "intermittent:NU[:PERIOD]"
bool parse_attack(const std::string& text, attack_schedule& out, std::string& error);

struct reward_noise {
  enum class kind { none, gaussian, cauchy } type = kind::none;
  double scale = 0.0;  ///< gaussian: standard deviation; cauchy: scale (infinite variance, as the paper allows)
};
/// "none", "gaussian:SIGMA", "cauchy:SCALE"
bool parse_noise(const std::string& text, reward_noise& out, std::string& error);

/// How epsilon_bar is set: the true epsilon(t_a) = max |Q-hat - Q*| as in the paper's simulations,
/// a fixed value, or a multiple of the true value.
/// ... or a bootstrap estimate from the agent's own training data alone, which a deployment can
/// compute (it never knows Q*): resample the t_a training transitions with replacement, re-run the
/// learner on each resample, and take a high quantile of max |Q-hat_b - Q-hat| over `resamples` runs.
struct epsilon_bar_policy {
  enum class kind { true_error, fixed, multiple, bootstrap } type = kind::true_error;
  double value = 1.0;                       ///< fixed: X; multiple: K; bootstrap: the quantile (default 0.9)
  std::size_t resamples = 20;               ///< bootstrap: B
  double apply(double true_epsilon) const;  ///< not for bootstrap (needs the data: bootstrap_epsilon_bar)
};
/// "true", "fixed:X", "multiple:K", "bootstrap[:B[:QUANTILE]]"
bool parse_epsilon_bar(const std::string& text, epsilon_bar_policy& out, std::string& error);

/// One observed training transition.
struct training_sample {
  std::uint32_t x, u, x_next;
  double r;
};

struct experiment_config {
  /// The plant: the paper's random walk built from `walk` (default), or an MDP read from a file
  /// (then walk.gamma and walk.reward are not used: the file gives them; edge and episode length apply).
  std::shared_ptr<const finite_mdp> model;
  std::string model_name;  ///< where the model came from (for descriptions)
  random_walk_options walk{};
  double training_exploration = 1.0;   ///< epsilon of the epsilon-greedy policy while learning Q-hat
  double detection_exploration = 0.3;  ///< epsilon while the adversary eavesdrops and while detecting
  std::size_t agent_episodes = 5;      ///< t_a in episodes
  std::size_t adversary_episodes = 1;  ///< t_b in episodes
  std::uint64_t detect_steps = 10000;  ///< t_c
  arithmetic arith = arithmetic::f64;
  attack_schedule attack{};
  reward_noise noise{};
  epsilon_bar_policy epsilon_bar{};
  detection_mode mode = detection_mode::paper;
  sequential_settings sequential{};
  std::uint64_t seed = 1;
};

/// The MDP a configuration runs: its model, or the random walk.
finite_mdp make_mdp(const experiment_config& config);
/// The plant in words: the random walk's readings, or the model file, its shape and gamma.
std::string describe_plant(const experiment_config& config);

/// The plant the simulation steps: alias tables over its rows, rewards, edges, interior states.
/// Every row (x, u) is padded to the widest row's width K: column c < K of cell x*M + u is the
/// row's c-th listed successor (a padding column has probability 0 and is never drawn), so a step
/// samples a column in O(1) and its state and reward are column_state / column_reward at
/// cell * K + c. For the random walk (every row lists all 11 states in order) the column is the
/// state, and the tables are the dense model's, draw for draw.
struct plant {
  const finite_mdp* mdp = nullptr;
  std::size_t width = 0;            // K
  bool columns_are_states = false;  // every row lists every state in order
  alias_tables next_state;          // one K-wide row per (x, u): draws a column
  std::vector<std::uint32_t> column_state;
  std::vector<double> column_reward;
  /// Per cell (empty: none): the row is uniform over every state (an estimate's unseen pair, where
  /// the row does not list every state): a step then draws x' uniformly instead of a column.
  std::vector<std::uint8_t> uniform;
  std::vector<std::uint32_t> interior;
  std::vector<std::uint8_t> restarts;  // per state: 1 if absorbing and the walk restarts there
  random_walk_options walk;
  /// Whether the loops over this plant take the random walk's compile-time shape (it has that shape
  /// and its columns are its states) or the runtime one. Tests clear it to check that both give the
  /// same bits.
  bool fixed_shape_loops = false;
  /// The true plant P.
  plant(const finite_mdp& m, const random_walk_options& w);
  /// An estimate of it (an adversary's P-hat): rows that list what m's rows list.
  plant(const finite_mdp& m, const random_walk_options& w, const transition_kernel& estimate);
  bool is_uniform(std::size_t cell) const { return !uniform.empty() && uniform[cell] != 0; }
};
/// The widest row a plant takes (columns are 16-bit in the walks' tables).
inline constexpr std::size_t max_plant_width = 65535;

/// Q-learning with alpha = 1/n(x,u) and epsilon-greedy exploration, resumable: train(a) then
/// train(b) gives exactly the Q-hat of train(a + b), so a sweep over agent episodes can snapshot one
/// run instead of repeating its prefix.
class q_learner {
 public:
  q_learner(const plant& world, double exploration, const reward_noise& noise, std::uint64_t stream_key);
  void train(std::size_t more_episodes);
  std::size_t episodes() const { return episodes_; }
  const plant& world() const { return *world_; }
  const std::vector<double>& q() const { return q_; }
  const std::vector<std::uint32_t>& visits() const { return visits_; }
  /// Keep every training transition from now on (for bootstrap_epsilon_bar).
  void record_history(bool on) { recording_ = on; }
  const std::vector<training_sample>& history() const { return history_; }

 private:
  template <typename Shape, bool Uniform, bool Record>
  void run(const Shape& shape, std::size_t more_episodes);
  bool recording_ = false;
  std::vector<training_sample> history_;
  const plant* world_;
  double exploration_;
  reward_noise noise_;
  rng g_;
  std::vector<double> q_;
  std::vector<std::uint32_t> visits_;
  std::uint32_t x_ = 0;
  std::size_t step_in_episode_ = 0, episodes_ = 0;
};

/// The adversary's eavesdropping with Algorithm 2 (bdd::sample_distribution), resumable in the same way.
class eavesdropper {
 public:
  /// sparse_only: the sparse estimator whatever the shape (tests compare the two).
  eavesdropper(const plant& world, const std::vector<double>& q_hat, double exploration, std::uint64_t stream_key,
               bool sparse_only = false);
  ~eavesdropper();
  void observe(std::size_t more_episodes);
  std::size_t episodes() const { return episodes_; }
  /// P-hat over the rows the plant lists (observed successors are listed ones): n(x,u,x')/n(x,u),
  /// or 1/N and the uniform flag for a pair never seen.
  transition_kernel p_hat() const;
  /// Whether the counts are the library's Algorithm 2 (bdd::sample_distribution, dense counts, for
  /// shapes of at most dense_estimator_counts counts) or the sparse estimator (one count per listed
  /// transition). Both give the same P-hat (tests/sim/experiment.cpp).
  bool library_estimator() const { return estimator_ || shaped_estimator_; }

 private:
  const plant* world_;
  double exploration_;
  rng g_;
  template <typename Shape, bool Sparse>
  void observe_in(const Shape& shape, std::size_t more_episodes);
  // Algorithm 2's counts, the library's own estimator: of the random walk's compile-time shape
  // (its loops then know every extent), or of the MDP's run-time shape on storage held here.
  std::unique_ptr<bdd::sample_distribution<walk_states, walk_actions>> estimator_;
  std::vector<std::uint64_t> storage_;  // (64-bit words: aligned to storage_alignment)
  std::unique_ptr<bdd::dynamic_sample_distribution<>> shaped_estimator_;
  // Beyond those shapes: per listed transition its count, per pair its visits.
  std::vector<std::uint32_t> sparse_counts_, sparse_visits_;
  std::vector<std::uint32_t> greedy_;
  std::uint32_t x_ = 0;
  std::size_t step_in_episode_ = 0, episodes_ = 0;
};

/// The bootstrap epsilon_bar: the `quantile` of max_cells |Q-hat_b - Q-hat| over `resamples` Q-learning
/// runs (alpha = 1/n) on resamples of `data` drawn with replacement, in the resampled order.
double bootstrap_epsilon_bar(const std::vector<training_sample>& data, const std::vector<double>& q_hat,
                             std::size_t actions, double gamma, std::size_t resamples, double quantile, rng& g);

/// The most counts (states x actions x states) for which the adversary uses the library's dense
/// estimator: 2^16 (256 KiB), which every walk fills and reads in microseconds. Beyond, a sparse one.
inline constexpr std::size_t dense_estimator_counts = std::size_t{1} << 16;

/// One-shot forms of the two above. Returns Q-hat (x*M + u).
std::vector<double> train_agent(const plant& world, std::size_t episodes, double exploration, const reward_noise& noise,
                                rng& g, std::vector<std::uint32_t>* visits = nullptr);

/// Algorithm 2 over the adversary's eavesdropping: `episodes` episodes of the agent's
/// epsilon-greedy policy on the true plant. Returns P-hat.
transition_kernel learn_plant(const plant& world, const std::vector<double>& q_hat, std::size_t episodes,
                              double exploration, rng& g);

/// What a run of the detector ends with, in double whatever the arithmetic.
struct detection_outcome {
  bool breach = false;               ///< paper: check() at t_c; sequential/epoch: an alarm at some t <= t_c
  bool latched = false;              ///< breached(): the latched alarm
  std::uint64_t alarm_sample = 0;    ///< when the latched alarm fired (0: never)
  std::uint64_t first_attacked = 0;  ///< index (from 1) of the first attacked transition (0: none)
  double threshold = 0;              ///< the reported cell's threshold (xi, or xi + r(T))
  double max_abs_mean = 0;           ///< largest |BDPM| among kept cells
  std::size_t x = 0, u = 0;
  int sign = 0;
  std::size_t cells_kept = 0;
  std::uint64_t samples = 0;
  double bound = 0;
  std::uint64_t attacked_steps = 0;
  std::vector<double> means;              ///< per cell D/T (NaN if unvisited)
  std::vector<std::uint32_t> visits;      ///< per cell T
  std::vector<std::uint64_t> trace_time;  ///< when a trace was asked for: t_c at each point
  std::vector<double> trace_max;          ///< ... and the largest |BDPM| among kept cells then
};

struct detection_request {
  const plant* truth = nullptr;
  const plant* spoof = nullptr;  ///< the adversary's P-hat; ignored when the schedule is none
  attack_schedule schedule{};
  std::uint64_t steps = 10000;
  double exploration = 0.3;
  reward_noise noise{};
  arithmetic arith = arithmetic::f64;
  double epsilon_bar = 0.0;
  std::size_t trace_points = 0;  ///< log-spaced points of the largest |BDPM| to record (0: none)
  detection_mode mode = detection_mode::paper;
  sequential_settings sequential{};
  /// Paper and sequential mode: the detector's min_samples, the t_c of the latch's first test. 0: the
  /// mode's own (paper: t_c, so that the latch tests once, at the end: Algorithm 1's single check;
  /// sequential: from the first sample). The epoch detector has none.
  std::uint64_t min_samples = 0;
};
/// One detection run with the real bdd::detector<11, 3, Value>.
detection_outcome run_detection(const detection_request& request, const std::vector<double>& q_hat, rng& g);

/// One transition as the detector is fed it (the reward in double, noise included).
struct observed_transition {
  std::uint32_t x, u, x_next;
  double r;
};
/// The transitions of one detection run, in order, and the index (from 1) of its first attacked one
/// (0: none). The plant's walk does not depend on the detector, so one recorded stream replayed into
/// any detector is what run_detection with the same request and generator would have fed it.
struct recorded_stream {
  std::vector<observed_transition> transitions;
  std::uint64_t first_attacked = 0;
};
/// The stream run_detection(request, q_hat, g) walks, recorded instead of watched (request.arith must
/// be f64: the rewards are kept in double).
recorded_stream record_stream(const detection_request& request, const std::vector<double>& q_hat, rng& g);
/// run_detection's outcome on a recorded stream, in double, by the run-time-shaped detector of
/// request.mode (the verdict fields and the alarm; not the per-cell tables or a trace).
detection_outcome replay_detection(const detection_request& request, const std::vector<double>& q_hat,
                                   const recorded_stream& stream);

/// Minimum value drift (the paper's Phi_min) and the per-cell drift |p~ (r + gamma v)|.
struct drift_report {
  double phi_min = 0;
  std::vector<double> drift;  // per cell, signed p~ (r + gamma v)
};
drift_report value_drift(const finite_mdp& mdp, const transition_kernel& p_hat, const std::vector<double>& v_star);

/// Per cell, the limits the theorems give: Theorem 1 (no attack), Theorem 3 (attack), Theorem 9 (a
/// fraction nu of attacked transitions). Exact expectations of d under P, P-hat and their mixture.
struct theory_limits {
  std::vector<double> secure, attacked, intermittent;
};
theory_limits bdpm_limits(const finite_mdp& mdp, const std::vector<double>& q_hat, const transition_kernel& p_hat,
                          double nu);
/// The largest |BDPM - limit| over the cells Algorithm 1 keeps at the run's t_c: T > t_c / (2 N M)
/// for the run's own N x M cells (pruned cells are not tested, so their error is no error of the test).
double max_error_over_kept(const detection_outcome& run, const std::vector<double>& limit);

/// One trial of the experiment: train, eavesdrop, a clean and an attacked detection run.
struct trial_result {
  double epsilon = 0;  ///< epsilon(t_a) = max |Q-hat - Q*|
  double epsilon_bar = 0;
  double phi_min = 0;
  double bound = 0;  ///< (1 + gamma) * epsilon_bar
  detection_outcome clean, attacked;
  std::vector<double> q_hat;
  transition_kernel p_hat;
};
/// What one trial's attack needs, built exactly as run_trial builds it: the agent trained for
/// config.agent_episodes from the trial's agent stream (recording its history when epsilon_bar is a
/// bootstrap), epsilon and epsilon_bar, and the adversary's P-hat and plant after
/// config.adversary_episodes of eavesdropping.
struct trial_setup {
  q_learner learner;
  double epsilon = 0, epsilon_bar = 0;
  transition_kernel p_hat;
  plant spoof;
};
trial_setup prepare_trial(const experiment_config& config, const plant& truth, const optimal_values& optimum,
                          std::uint64_t trial);

struct trial_options {
  std::size_t trace_points = 0;
  bool keep_tables = false;
};
/// Trial `trial` of the point (config.agent_episodes, config.adversary_episodes). Its random streams:
///   agent training      keyed by (seed, trial)             -- shared by every point of the trial
///   eavesdropping       keyed by (seed, agent episodes, trial)
///   clean detection     keyed by (seed, agent episodes, trial) -- no adversary, so shared across t_b
///   attacked detection  keyed by (seed, agent episodes, adversary episodes, trial)
/// so a point's result never depends on the grid it is computed in, and the grid can grow each run
/// from the previous point's prefix (common random numbers) and give exactly what run_trial gives.
trial_result run_trial(const experiment_config& config, const finite_mdp& mdp, const optimal_values& optimum,
                       std::uint64_t trial, const trial_options& options = {});

std::uint64_t agent_stream(std::uint64_t seed, std::uint64_t trial);
std::uint64_t adversary_stream(std::uint64_t seed, std::size_t agent_episodes, std::uint64_t trial);
std::uint64_t clean_stream(std::uint64_t seed, std::size_t agent_episodes, std::uint64_t trial);
std::uint64_t attack_stream(std::uint64_t seed, std::size_t agent_episodes, std::size_t adversary_episodes,
                            std::uint64_t trial);
double q_error(const std::vector<double>& q_hat, const optimal_values& optimum);
/// epsilon_bar under the config's policy: the bootstrap reads the learner's recorded history.
double epsilon_bar_for(const experiment_config& config, const q_learner& learner, double true_epsilon,
                       std::uint64_t trial);
detection_request make_request(const experiment_config& config, const plant& truth, double epsilon_bar);

}  // namespace bdd::sim

#endif  // BDD_SIM_EXPERIMENT_HPP
