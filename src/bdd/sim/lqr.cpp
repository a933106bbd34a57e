// SPDX-License-Identifier: MIT
// bdd/sim/lqr.cpp -- the linear-quadratic study's plant, agent, adversary and monitor (lqr.hpp).
#include "bdd/sim/lqr.hpp"

#include <algorithm>
#include <bdd/calibration.hpp>
#include <bdd/deviation_detector.hpp>
#include <bdd/deviation_epoch_detector.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "bdd/sim/io.hpp"

namespace bdd::sim {

namespace {

// ---- small dense algebra ----------------------------------------------------------------------------
matrix multiply(const matrix& x, const matrix& y) {
  matrix out(x.rows, y.cols);
  for (std::size_t i = 0; i < x.rows; ++i) {
    for (std::size_t k = 0; k < x.cols; ++k) {
      const double a = x(i, k);
      for (std::size_t j = 0; j < y.cols; ++j) out(i, j) += a * y(k, j);
    }
  }
  return out;
}
matrix add(const matrix& x, const matrix& y) {
  matrix out = x;
  for (std::size_t i = 0; i < out.a.size(); ++i) out.a[i] += y.a[i];
  return out;
}
double frobenius(const matrix& x) {
  double s = 0;
  for (double v : x.a) s += v * v;
  return std::sqrt(s);
}
// y = M v, into M.rows values at y (v: M.cols values). The per-step paths below write into buffers
// sized once a run, so that a step allocates nothing.
void times_into(const matrix& M, const double* v, double* y) {
  for (std::size_t i = 0; i < M.rows; ++i) {
    double s = 0;
    for (std::size_t j = 0; j < M.cols; ++j) s += M(i, j) * v[j];
    y[i] = s;
  }
}
// L with L L' = S for a symmetric positive definite S; false if S is not.
bool cholesky(const matrix& S, matrix& L) {
  const std::size_t n = S.rows;
  L = matrix(n, n);
  for (std::size_t j = 0; j < n; ++j) {
    double d = S(j, j);
    for (std::size_t k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    L(j, j) = std::sqrt(d);
    for (std::size_t i = j + 1; i < n; ++i) {
      double s = S(i, j);
      for (std::size_t k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / L(j, j);
    }
  }
  return true;
}
// Solves M X = Y (M square) by Gaussian elimination with partial pivoting; false if M is singular
// to working precision (a pivot below 1e-14 of the largest entry).
bool solve(matrix M, matrix Y, matrix& X) {
  const std::size_t n = M.rows;
  double scale = 0;
  for (double v : M.a) scale = std::max(scale, std::fabs(v));
  if (!(scale > 0) || !std::isfinite(scale)) return false;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(M(r, c)) > std::fabs(M(pivot, c))) pivot = r;
    if (!(std::fabs(M(pivot, c)) > 1e-14 * scale)) return false;
    if (pivot != c) {
      for (std::size_t j = 0; j < n; ++j) std::swap(M(c, j), M(pivot, j));
      for (std::size_t j = 0; j < Y.cols; ++j) std::swap(Y(c, j), Y(pivot, j));
    }
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = M(r, c) / M(c, c);
      if (f == 0.0) continue;
      for (std::size_t j = c; j < n; ++j) M(r, j) -= f * M(c, j);
      for (std::size_t j = 0; j < Y.cols; ++j) Y(r, j) -= f * Y(c, j);
    }
  }
  X = matrix(n, Y.cols);
  for (std::size_t j = 0; j < Y.cols; ++j) {
    for (std::size_t ri = n; ri-- > 0;) {
      double s = Y(ri, j);
      for (std::size_t k = ri + 1; k < n; ++k) s -= M(ri, k) * X(k, j);
      X(ri, j) = s / M(ri, ri);
    }
  }
  for (double v : X.a)
    if (!std::isfinite(v)) return false;
  return true;
}

// ---- the plant file ---------------------------------------------------------------------------------
// What is echoed of a bad field: printable ASCII, at most 40 characters.
std::string shown_text(const std::string& s) {
  std::string out;
  for (const char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7F) ? c : '?';
  return s.size() > 40 ? out + "..." : out;
}
bool strict_number(const std::string& token, double& out) {
  if (token.empty()) return false;
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(out);
}

}  // namespace

bool parse_lqr_plant(const std::string& text, const std::string& name, lqr_plant& out, std::string& error) {
  static const char* const keys[] = {"states", "inputs", "gamma", "horizon", "A",   "B",
                                     "Q",      "R",      "noise", "start",   "gain"};
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::size_t> line_of;
  std::istringstream lines(text);
  std::string line;
  std::size_t number = 0;
  const auto fail = [&](std::size_t at, const std::string& what) {
    error = name + (at ? ":" + std::to_string(at) : std::string()) + ": " + what;
    return false;
  };
  while (std::getline(lines, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream tokens(line);
    std::string key, token;
    if (!(tokens >> key)) continue;
    if (std::find(std::begin(keys), std::end(keys), key) == std::end(keys)) {
      return fail(number, "unknown key '" + shown_text(key) +
                              "' (states, inputs, gamma, horizon, A, B, Q, R, noise, "
                              "start, gain)");
    }
    if (values.count(key))
      return fail(number, "'" + key + "' given twice (first on line " + std::to_string(line_of[key]) + ")");
    std::vector<double> v;
    while (tokens >> token) {
      double x = 0;
      if (!strict_number(token, x))
        return fail(number, "'" + key + "': '" + shown_text(token) + "' is not a finite number");
      v.push_back(x);
      if (v.size() > 1024) return fail(number, "'" + key + "': more than 1024 values");
    }
    if (v.empty()) return fail(number, "'" + key + "' has no value");
    values[key] = v;
    line_of[key] = number;
  }
  for (const char* k : keys) {
    if (!values.count(k)) return fail(0, std::string("no '") + k + "' line");
  }
  const auto count = [&](const char* key, double lo, double hi, std::size_t& dst) {
    const auto& v = values[key];
    if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < lo || v[0] > hi) {
      return fail(line_of[key], std::string("'") + key + "' needs one integer from " + std::to_string(std::size_t(lo)) +
                                    " to " + std::to_string(std::size_t(hi)));
    }
    dst = static_cast<std::size_t>(v[0]);
    return true;
  };
  lqr_plant p;
  if (!count("states", 1, max_lqr_states, p.n) || !count("inputs", 1, max_lqr_inputs, p.m) ||
      !count("horizon", 1, 1000000, p.horizon)) {
    return false;
  }
  const auto& g = values["gamma"];
  if (g.size() != 1 || !(g[0] > 0.0 && g[0] < 1.0)) return fail(line_of["gamma"], "'gamma' needs one number in (0, 1)");
  p.gamma = g[0];
  const auto shaped = [&](const char* key, std::size_t rows, std::size_t cols, matrix& dst) {
    const auto& v = values[key];
    if (v.size() != rows * cols) {
      return fail(line_of[key], std::string("'") + key + "' needs " + std::to_string(rows * cols) + " values (" +
                                    std::to_string(rows) + " x " + std::to_string(cols) + ", row by row), not " +
                                    std::to_string(v.size()));
    }
    dst = matrix(rows, cols);
    dst.a = v;
    return true;
  };
  matrix start;
  if (!shaped("A", p.n, p.n, p.A) || !shaped("B", p.n, p.m, p.B) || !shaped("Q", p.n, p.n, p.Q) ||
      !shaped("R", p.m, p.m, p.R) || !shaped("noise", p.n, p.n, p.noise) || !shaped("start", 1, p.n, start) ||
      !shaped("gain", p.m, p.n, p.initial_gain)) {
    return false;
  }
  const auto symmetric = [](const matrix& M) {
    for (std::size_t i = 0; i < M.rows; ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (M(i, j) != M(j, i)) return false;
    return true;
  };
  matrix L;
  if (!symmetric(p.Q)) return fail(line_of["Q"], "'Q' is not symmetric");
  matrix q_shifted = p.Q;
  double q_scale = 0;
  for (double v : p.Q.a) q_scale = std::max(q_scale, std::fabs(v));
  for (std::size_t i = 0; i < p.n; ++i) q_shifted(i, i) += 1e-12 * (q_scale > 0 ? q_scale : 1.0);
  if (!cholesky(q_shifted, L)) return fail(line_of["Q"], "'Q' is not positive semidefinite");
  if (!symmetric(p.R) || !cholesky(p.R, L)) return fail(line_of["R"], "'R' is not symmetric positive definite");
  if (!symmetric(p.noise) || !cholesky(p.noise, p.noise_factor)) {
    return fail(line_of["noise"], "'noise' (the covariance of w) is not symmetric positive definite");
  }
  for (double s : start.a)
    if (s < 0) return fail(line_of["start"], "'start' needs half-ranges >= 0");
  p.start = start.a;
  out = p;
  return true;
}

bool read_lqr_plant(const std::string& path, lqr_plant& out, std::string& error) {
  std::string text;
  return read_text_file(path, text, error) && parse_lqr_plant(text, path, out, error);
}

double standard_normal(rng& g) {
  const double a = 1.0 - g.uniform(), b = g.uniform();
  return std::sqrt(-2.0 * std::log(a)) * std::cos(6.283185307179586 * b);
}

namespace {

// z = (x, u) and the features of Q-hat: z_i z_j for i <= j, then 1.
void join_into(const std::vector<double>& x, const std::vector<double>& u, std::vector<double>& z) {
  z.assign(x.begin(), x.end());
  z.insert(z.end(), u.begin(), u.end());
}
std::size_t feature_count(std::size_t p) { return p * (p + 1) / 2 + 1; }
void features(const std::vector<double>& z, std::vector<double>& phi) {
  phi.clear();
  for (std::size_t i = 0; i < z.size(); ++i)
    for (std::size_t j = i; j < z.size(); ++j) phi.push_back(z[i] * z[j]);
  phi.push_back(1.0);
}
double reward_of(const lqr_plant& p, const std::vector<double>& x, const std::vector<double>& u) {
  double c = 0;
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t j = 0; j < p.n; ++j) c += x[i] * p.Q(i, j) * x[j];
  for (std::size_t i = 0; i < p.m; ++i)
    for (std::size_t j = 0; j < p.m; ++j) c += u[i] * p.R(i, j) * u[j];
  return -c;
}
// The buffers of a step: the action, the noise, and the products on the way; sized for the plant.
struct step_buffers {
  std::vector<double> u, mean, bu, e, w, greedy;
  explicit step_buffers(const lqr_plant& p) : u(p.m), mean(p.n), bu(p.n), e(p.n), w(p.n), greedy(p.m) {}
};
// out = mean + factor e, e ~ N(0, I) drawn in order (out may not be mean).
void noisy_into(const matrix& factor, const std::vector<double>& mean, rng& g, step_buffers& b,
                std::vector<double>& out) {
  for (double& v : b.e) v = standard_normal(g);
  times_into(factor, b.e.data(), b.w.data());
  out.resize(mean.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = mean[i] + b.w[i];
}
// u = K x + exploration * N(0, I)
void act_into(const matrix& K, const std::vector<double>& x, double exploration, rng& g, std::vector<double>& u) {
  times_into(K, x.data(), u.data());
  if (exploration > 0)
    for (double& v : u) v += exploration * standard_normal(g);
}
// mean = A x + B u, B u formed in bu (each A.rows values).
void linear_mean_into(const matrix& A, const matrix& B, const std::vector<double>& x, const std::vector<double>& u,
                      std::vector<double>& mean, std::vector<double>& bu) {
  times_into(A, x.data(), mean.data());
  times_into(B, u.data(), bu.data());
  for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += bu[i];
}
// x_next and r of a step of the plant (or of a model of it: A, B and its noise factor).
void step_into(const lqr_plant& p, const matrix& A, const matrix& B, const matrix& noise_factor,
               const std::vector<double>& x, const std::vector<double>& u, rng& g, step_buffers& b,
               std::vector<double>& x_next, double& r) {
  r = reward_of(p, x, u);
  linear_mean_into(A, B, x, u, b.mean, b.bu);
  noisy_into(noise_factor, b.mean, g, b, x_next);
}

// c + z' H z for z = (x, u), without forming z: the terms in the order of z's indices.
double quadratic_form(const matrix& H, double c, const double* x, std::size_t n, const double* u, std::size_t m) {
  double s = c;
  for (std::size_t i = 0; i < n + m; ++i) {
    const double zi = i < n ? x[i] : u[i - n];
    for (std::size_t j = 0; j < n; ++j) s += zi * H(i, j) * x[j];
    for (std::size_t j = 0; j < m; ++j) s += zi * H(i, n + j) * u[j];
  }
  return s;
}
// V-hat(x) = Q-hat(x, K x), with K x into `greedy` (m values).
double value_into(const quadratic_q& q, const std::vector<double>& x, std::vector<double>& greedy) {
  times_into(q.K, x.data(), greedy.data());
  return quadratic_form(q.H, q.c, x.data(), x.size(), greedy.data(), greedy.size());
}

}  // namespace

double quadratic_q::operator()(const std::vector<double>& x, const std::vector<double>& u) const {
  return quadratic_form(H, c, x.data(), x.size(), u.data(), u.size());
}
double quadratic_q::value(const std::vector<double>& x) const {
  std::vector<double> greedy(K.rows);
  return value_into(*this, x, greedy);
}

void plant_step(const lqr_plant& p, const std::vector<double>& x, const std::vector<double>& u, rng& g,
                std::vector<double>& x_next, double& r) {
  step_buffers b(p);
  step_into(p, p.A, p.B, p.noise_factor, x, u, g, b, x_next, r);
}

std::vector<double> start_state(const lqr_plant& p, rng& g) {
  std::vector<double> x(p.n);
  for (std::size_t i = 0; i < p.n; ++i) x[i] = p.start[i] * (2.0 * g.uniform() - 1.0);
  return x;
}

namespace {
// Runs the loop u = K x + exploration noise for `samples` transitions in episodes of the horizon.
std::vector<lqr_transition> run_loop(const lqr_plant& p, const matrix& K, std::uint64_t samples, double exploration,
                                     rng& g) {
  std::vector<lqr_transition> out;
  out.reserve(samples);
  std::vector<double> x;
  step_buffers b(p);
  for (std::uint64_t k = 0; k < samples; ++k) {
    if (k % p.horizon == 0) x = start_state(p, g);
    lqr_transition t;
    t.x = x;
    t.u.resize(p.m);
    act_into(K, x, exploration, g, t.u);
    step_into(p, p.A, p.B, p.noise_factor, t.x, t.u, g, b, t.x_next, t.r);
    x = t.x_next;
    out.push_back(std::move(t));
  }
  return out;
}
}  // namespace

quadratic_q train_lqr_agent(const lqr_plant& p, std::uint64_t samples, double exploration, unsigned iterations,
                            rng& g) {
  const std::vector<lqr_transition> data = run_loop(p, p.initial_gain, samples, exploration, g);
  const std::size_t dim = p.n + p.m, f = feature_count(dim);
  quadratic_q q;
  q.K = p.initial_gain;
  q.H = matrix(dim, dim);
  q.valid = false;
  std::vector<double> phi, phi_next, z, greedy(p.m);
  for (unsigned it = 0; it < iterations; ++it) {
    // LSTD-Q for the policy u = K x: sum phi (phi - gamma phi')' w = sum phi r
    matrix M(f, f), b(f, 1);
    for (const auto& t : data) {
      join_into(t.x, t.u, z);
      features(z, phi);
      times_into(q.K, t.x_next.data(), greedy.data());
      join_into(t.x_next, greedy, z);
      features(z, phi_next);
      for (std::size_t i = 0; i < f; ++i) {
        for (std::size_t j = 0; j < f; ++j) M(i, j) += phi[i] * (phi[j] - p.gamma * phi_next[j]);
        b(i, 0) += phi[i] * t.r;
      }
    }
    matrix w;
    if (!solve(M, b, w)) return q;  // too few samples for the features: the agent failed
    std::size_t k = 0;
    for (std::size_t i = 0; i < dim; ++i) {
      for (std::size_t j = i; j < dim; ++j, ++k) {
        if (i == j) {
          q.H(i, i) = w(k, 0);
        } else {
          q.H(i, j) = q.H(j, i) = w(k, 0) / 2.0;
        }
      }
    }
    q.c = w(k, 0);
    // improvement: K = -H_uu^-1 H_ux (H_uu must be positive definite: a maximum over u, rewards
    // being negative costs)
    matrix huu(p.m, p.m), hux(p.m, p.n), L;
    for (std::size_t i = 0; i < p.m; ++i) {
      for (std::size_t j = 0; j < p.m; ++j) huu(i, j) = -q.H(p.n + i, p.n + j);
      for (std::size_t j = 0; j < p.n; ++j) hux(i, j) = q.H(p.n + i, j);
    }
    if (!cholesky(huu, L)) return q;
    matrix K;
    if (!solve(huu, hux, K)) return q;  // -H_uu K = H_ux with -H_uu positive definite: K = -H_uu^-1 H_ux
    double change = 0;
    for (std::size_t i = 0; i < K.a.size(); ++i) change = std::max(change, std::fabs(K.a[i] - q.K.a[i]));
    q.K = K;
    if (change < 1e-10) break;
  }
  // Q-hat for the final K (the improvement step's gain): one more evaluation would change it little;
  // the monitor's d uses this H with this K, as the deployed agent does.
  q.valid = true;
  return q;
}

linear_model fit_linear_model(const std::vector<lqr_transition>& seen, std::size_t n, std::size_t m) {
  const std::size_t dim = n + m;
  linear_model model;
  if (seen.size() < dim + 2) return model;
  // Theta' = (Z Z')^-1 Z X'  with rows of Z the z = (x, u), X' the next states
  matrix zz(dim, dim), zx(dim, n);
  std::vector<double> z;
  for (const auto& t : seen) {
    join_into(t.x, t.u, z);
    for (std::size_t i = 0; i < dim; ++i) {
      for (std::size_t j = 0; j < dim; ++j) zz(i, j) += z[i] * z[j];
      for (std::size_t j = 0; j < n; ++j) zx(i, j) += z[i] * t.x_next[j];
    }
  }
  matrix theta_t;
  if (!solve(zz, zx, theta_t)) return model;
  model.A = matrix(n, n);
  model.B = matrix(n, m);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) model.A(i, j) = theta_t(j, i);
    for (std::size_t j = 0; j < m; ++j) model.B(i, j) = theta_t(n + j, i);
  }
  matrix sigma(n, n);
  std::vector<double> mean(n), bu(n);
  for (const auto& t : seen) {
    linear_mean_into(model.A, model.B, t.x, t.u, mean, bu);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) sigma(i, j) += (t.x_next[i] - mean[i]) * (t.x_next[j] - mean[j]);
  }
  for (double& v : sigma.a) v /= static_cast<double>(seen.size() - dim);
  model.valid = cholesky(sigma, model.noise_factor);
  return model;
}

bool closed_loop_stable(const lqr_plant& p, const matrix& K) {
  matrix M = add(p.A, multiply(p.B, K));
  for (int k = 0; k < 10; ++k) {  // M^1024
    M = multiply(M, M);
    const double norm = frobenius(M);
    if (!std::isfinite(norm) || norm > 1e100) return false;
  }
  return frobenius(M) < 1.0;
}

std::size_t lqr_cell(const std::vector<double>& edges, double value) {
  return static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), value) - edges.begin());
}

namespace {
// d = Q-hat(x, u) - r - gamma V-hat(x'), with K x' into `greedy`.
double deviation_of(const lqr_plant& p, const quadratic_q& q, const std::vector<double>& x,
                    const std::vector<double>& u, double r, const std::vector<double>& x_next,
                    std::vector<double>& greedy) {
  return q(x, u) - r - p.gamma * value_into(q, x_next, greedy);
}
using lqr_detector = dynamic_deviation_detector<double, sequential_threshold<double>>;
}  // namespace

bool calibrate_cells(const std::vector<std::size_t>& cells, const std::vector<double>& d, std::size_t n_cells,
                     const lqr_run_options& o, lqr_monitor_setup& setup) {
  setup.valid = false;
  // each cell's sample standard deviation of d: sigma is the largest times the factor
  std::vector<double> n(n_cells, 0), s1(n_cells, 0), s2(n_cells, 0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (cells[k] >= n_cells || !std::isfinite(d[k])) return false;
    n[cells[k]] += 1;
    s1[cells[k]] += d[k];
  }
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const double mean = s1[cells[k]] / n[cells[k]];
    s2[cells[k]] += (d[k] - mean) * (d[k] - mean);
  }
  double sd = 0;
  for (std::size_t c = 0; c < n_cells; ++c) {
    if (n[c] < 2) return false;
    sd = std::max(sd, std::sqrt(s2[c] / (n[c] - 1)));
  }
  setup.sigma = o.sigma_factor * sd;
  if (!(setup.sigma > 0) || !std::isfinite(setup.sigma)) return false;
  std::vector<unsigned char> storage(lqr_detector::storage_bytes(n_cells));
  lqr_detector clean;
  if (clean.init(n_cells, storage.data(), storage.size()) != storage_status::ok) return false;
  if (clean.configure_from_double(1e12, 0, sequential_options{o.alpha, setup.sigma, 64.0}) != status::ok) return false;
  for (std::size_t k = 0; k < cells.size(); ++k)
    if (clean.update(cells[k], d[k]) != status::ok) return false;
  setup.reference.assign(n_cells, 0.0);
  calibration_options co;
  co.alpha = o.calibration_alpha;
  co.sigma = setup.sigma;
  co.min_samples = 2;
  if (calibrate(clean, co, setup.reference.data(), setup.bound) != status::ok) return false;
  setup.valid = true;
  return true;
}

std::vector<double> quantile_edges(std::vector<double> values, std::size_t bins) {
  std::vector<double> edges;
  std::sort(values.begin(), values.end());
  for (std::size_t k = 1; k < bins && !values.empty(); ++k) edges.push_back(values[k * values.size() / bins]);
  return edges;
}

lqr_monitor_setup calibrate_lqr_monitor(const lqr_plant& p, const quadratic_q& q, const lqr_run_options& o, rng& g) {
  lqr_monitor_setup setup;
  if (!q.valid || o.bins < 1) return setup;
  const std::vector<lqr_transition> run = run_loop(p, q.K, o.calibration_steps, o.deployment_exploration, g);
  std::vector<double> values, d, greedy(p.m);
  values.reserve(run.size());
  d.reserve(run.size());
  for (const auto& t : run) {
    values.push_back(value_into(q, t.x, greedy));
    d.push_back(deviation_of(p, q, t.x, t.u, t.r, t.x_next, greedy));
    if (!std::isfinite(values.back()) || !std::isfinite(d.back())) return setup;
  }
  setup.edges = quantile_edges(values, o.bins);
  std::vector<std::size_t> cells(run.size());
  for (std::size_t k = 0; k < run.size(); ++k) cells[k] = lqr_cell(setup.edges, values[k]);
  calibrate_cells(cells, d, o.bins, o, setup);
  return setup;
}

std::vector<lqr_transition> eavesdrop(const lqr_plant& p, const quadratic_q& q, std::uint64_t samples,
                                      double exploration, rng& g) {
  return run_loop(p, q.K, samples, exploration, g);
}

bool monitored_run(const lqr_plant& p, const quadratic_q& q, const lqr_monitor_setup& setup, const lqr_run_options& o,
                   const linear_model* model, rng& g) {
  // A monitor that could not be set up, or an adversary without a model, fails closed: an alarm.
  if (!setup.valid || (model != nullptr && !model->valid)) return true;
  std::vector<unsigned char> storage(lqr_detector::storage_bytes(o.bins));
  lqr_detector monitor;
  if (monitor.init(o.bins, storage.data(), storage.size()) != storage_status::ok) return true;
  if (monitor.configure_with_reference_from_double(setup.reference.data(), setup.bound, 0,
                                                   sequential_options{o.alpha, setup.sigma, 64.0}) != status::ok) {
    return true;
  }
  std::vector<double> x, x_next;
  double r = 0;
  step_buffers b(p);
  for (std::uint64_t k = 0; k < o.detect_steps; ++k) {
    if (k % p.horizon == 0) x = start_state(p, g);  // the adversary relays the real reset state
    act_into(q.K, x, o.deployment_exploration, g, b.u);
    if (model == nullptr) {
      step_into(p, p.A, p.B, p.noise_factor, x, b.u, g, b, x_next, r);
    } else {
      // the synchronous attack: the agent sees its own (x, u) answered by the adversary's model,
      // with the reward the cost gives it (a noise-free function of (x, u))
      step_into(p, model->A, model->B, model->noise_factor, x, b.u, g, b, x_next, r);
    }
    const double d = deviation_of(p, q, x, b.u, r, x_next, b.greedy);
    // a sample the monitor refuses (d not finite, or out of range) leaves the loop unmonitored:
    // counted as an alarm, as a caller that fails safe would
    if (monitor.update(lqr_cell(setup.edges, value_into(q, x, b.greedy)), d) != status::ok) return true;
    x.swap(x_next);
  }
  return monitor.breached();
}

change_alarms first_alarms(const lqr_plant& p, const quadratic_q& q, const lqr_monitor_setup& setup,
                           const lqr_run_options& o, const plant_change& change, std::uint64_t window, rng& g) {
  change_alarms out;
  if (!setup.valid) return {1, 1};
  std::vector<unsigned char> sequential_storage(lqr_detector::storage_bytes(o.bins)),
      epoch_storage(dynamic_deviation_epoch_detector<double>::storage_bytes(o.bins));
  lqr_detector sequential;
  dynamic_deviation_epoch_detector<double> epoch;
  const sequential_options options{o.alpha, setup.sigma, 64.0};
  if (sequential.init(o.bins, sequential_storage.data(), sequential_storage.size()) != storage_status::ok ||
      sequential.configure_with_reference_from_double(setup.reference.data(), setup.bound, 0, options) != status::ok) {
    out.sequential = 1;
  }
  if (epoch.init(o.bins, epoch_storage.data(), epoch_storage.size()) != storage_status::ok ||
      epoch.configure_with_reference_from_double(setup.reference.data(), setup.bound, window, options) != status::ok) {
    out.epoch = 1;
  }
  std::vector<double> x, x_next;
  double r = 0;
  step_buffers b(p);
  for (std::uint64_t k = 0; k < o.detect_steps && (out.sequential == 0 || out.epoch == 0); ++k) {
    if (k % p.horizon == 0) x = start_state(p, g);
    act_into(q.K, x, o.deployment_exploration, g, b.u);
    step_into(p, p.A, p.B, p.noise_factor, x, b.u, g, b, x_next, r);
    if (k >= change.at) {
      const double progress =
          change.ramp == 0 ? 1.0
                           : std::min(1.0, static_cast<double>(k - change.at + 1) / static_cast<double>(change.ramp));
      x_next[change.row] += change.size * progress * x[change.col];
    }
    const double d = deviation_of(p, q, x, b.u, r, x_next, b.greedy);
    const std::size_t cell = lqr_cell(setup.edges, value_into(q, x, b.greedy));
    if (out.sequential == 0 && (sequential.update(cell, d) != status::ok || sequential.breached()))
      out.sequential = k + 1;
    if (out.epoch == 0 && (epoch.update(cell, d) != status::ok || epoch.breached())) out.epoch = k + 1;
    x.swap(x_next);
  }
  return out;
}

double lqr_drift(const lqr_plant& p, const quadratic_q& q, const linear_model& model,
                 const std::vector<lqr_transition>& states) {
  if (!model.valid || states.empty()) return std::nan("");
  // V-hat(x) = x' P x + c with P = [I; K]' H [I; K]
  const std::size_t n = p.n, dim = p.n + p.m;
  matrix IK(dim, n);
  for (std::size_t i = 0; i < n; ++i) IK(i, i) = 1.0;
  for (std::size_t i = 0; i < p.m; ++i)
    for (std::size_t j = 0; j < n; ++j) IK(n + i, j) = q.K(i, j);
  matrix IKt(n, dim);
  for (std::size_t i = 0; i < dim; ++i)
    for (std::size_t j = 0; j < n; ++j) IKt(j, i) = IK(i, j);
  const matrix P = multiply(IKt, multiply(q.H, IK));
  const auto trace_p = [&](const matrix& factor) {  // tr(P Sigma) with Sigma = L L'
    const matrix sigma = multiply(factor, [&] {
      matrix t(factor.cols, factor.rows);
      for (std::size_t i = 0; i < factor.rows; ++i)
        for (std::size_t j = 0; j < factor.cols; ++j) t(j, i) = factor(i, j);
      return t;
    }());
    double s = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) s += P(i, j) * sigma(j, i);
    return s;
  };
  const double noise_shift = trace_p(model.noise_factor) - trace_p(p.noise_factor);
  const auto quad = [&](const std::vector<double>& v) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) s += v[i] * P(i, j) * v[j];
    return s;
  };
  double sq = 0;
  std::vector<double> spoofed(n), real(n), bu(n);
  for (const auto& t : states) {
    linear_mean_into(model.A, model.B, t.x, t.u, spoofed, bu);
    linear_mean_into(p.A, p.B, t.x, t.u, real, bu);
    const double drift = p.gamma * (quad(spoofed) - quad(real) + noise_shift);
    sq += drift * drift;
  }
  return std::sqrt(sq / static_cast<double>(states.size()));
}

}  // namespace bdd::sim
