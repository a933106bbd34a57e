// SPDX-License-Identifier: MIT
// What a controller other than a Q-table pays on the device to feed the deviation detector: forming
// its own TD error d = Q-hat(x, u) - r - gamma Q-hat(x', K x') for the quadratic Q-function of
// bdd-sim lqr (Q-hat(x, u) = z'Hz + c, z = (x, u)), in float, at TD_STATES states and one input (2: the
// double integrator, 4: the linearised cart-pole) -- TD_FORM 1 -- and feeding a deviation to
// bdd::deviation_detector<32, float>::update -- TD_FORM 0 --, TD_CALLS calls; td_error_cost.cmake
// counts the instructions inside the function and libgcc's helpers under QEMU and divides the
// difference of two call counts by the difference.
#include <bdd/deviation_detector.hpp>
#include <cstddef>

extern "C" void bdd_semihost_write(const char* text);

namespace td_probe {

template <std::size_t N, std::size_t M>
struct quadratic {
  float H[N + M][N + M];  // symmetric
  float c;
  float K[M][N];  // u = K x
  float gamma;
};

// Both quadratic forms in full (no use of the symmetry): the plain loops a controller would write.
template <std::size_t N, std::size_t M>
__attribute__((noinline)) float deviation(const quadratic<N, M>& q, const float* x, const float* u, float r,
                                          const float* x_next) {
  float z[N + M], zn[N + M];
  for (std::size_t i = 0; i < N; ++i) {
    z[i] = x[i];
    zn[i] = x_next[i];
  }
  for (std::size_t i = 0; i < M; ++i) {
    z[N + i] = u[i];
    float s = 0.0f;
    for (std::size_t j = 0; j < N; ++j) s += q.K[i][j] * x_next[j];
    zn[N + i] = s;
  }
  float now = q.c, next = q.c;
  for (std::size_t i = 0; i < N + M; ++i) {
    float row = 0.0f, row_next = 0.0f;
    for (std::size_t j = 0; j < N + M; ++j) {
      row += q.H[i][j] * z[j];
      row_next += q.H[i][j] * zn[j];
    }
    now += z[i] * row;
    next += zn[i] * row_next;
  }
  return now - r - q.gamma * next;
}

}  // namespace td_probe

namespace {
constexpr std::size_t n = TD_STATES, m = 1;
volatile float sink;
bdd::deviation_detector<32, float, bdd::paper_threshold<float>> monitor;
// The samples come from constant tables, so that the loop itself does no float arithmetic: on cores
// without an FPU the soft-float helpers then run for the measured function alone.
#if TD_FORM
td_probe::quadratic<n, m> q;
float x[n], x_next[n], u[m];
constexpr float states_table[17] = {-0.08f, -0.07f, -0.06f, -0.05f, -0.04f, -0.03f, -0.02f, -0.01f, 0.0f,
                                    0.01f,  0.02f,  0.03f,  0.04f,  0.05f,  0.06f,  0.07f,  0.08f};
float (*volatile form)(const td_probe::quadratic<n, m>&, const float*, const float*, float,
                       const float*) = &td_probe::deviation<n, m>;
#else
constexpr float deviations_table[13] = {-0.6f, -0.5f, -0.4f, -0.3f, -0.2f, -0.1f, 0.0f,
                                        0.1f,  0.2f,  0.3f,  0.4f,  0.5f,  0.6f};
bdd::status (bdd::deviation_detector<32, float, bdd::paper_threshold<float>>::*volatile feed)(std::size_t, float) =
    &bdd::deviation_detector<32, float, bdd::paper_threshold<float>>::update;
#endif
}  // namespace

int main() {
#if TD_FORM
  for (std::size_t i = 0; i < n + m; ++i)
    for (std::size_t j = 0; j < n + m; ++j) q.H[i][j] = -0.25f * static_cast<float>(1 + (i + j) % 3);
  q.c = -1.5f;
  q.gamma = 0.95f;
  for (std::size_t j = 0; j < n; ++j) q.K[0][j] = -0.5f;
#endif
  // a bound no deviation here reaches: every update() is the accumulation path, no alarm
  if (monitor.configure(1000.0f, 0) != bdd::status::ok) return 2;
  for (unsigned k = 0; k < TD_CALLS; ++k) {
#if TD_FORM
    // TD_FORM 1: forming d alone
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = states_table[(k + i) % 17];
      x_next[i] = states_table[(k + 3 * i) % 17];
    }
    u[0] = states_table[(5 * k) % 17];
    sink = form(q, x, u, -0.5f, x_next);
#else
    // TD_FORM 0: feeding the detector alone
    if ((monitor.*feed)(k % 32, deviations_table[k % 13]) != bdd::status::ok) return 3;
#endif
  }
  bdd_semihost_write("td probe done\n");
  return 0;
}
