// SPDX-License-Identifier: MIT
// bdd-sim train: a trained Q-hat exported for firmware.

#include <bdd/numeric.hpp>
#include <bdd/sim/experiment.hpp>
#include <bdd/sim/io.hpp>
#include <bdd/sim/mdp.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

namespace {

// The C++ keywords (and std, bdd: a namespace of those names would collide), as one list of words.
bool is_cpp_keyword(const std::string& s) {
  static const std::string keywords =
      " alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t char32_t"
      " class compl concept const consteval constexpr constinit const_cast continue co_await co_return co_yield"
      " decltype default delete do double dynamic_cast else enum explicit export extern false float for friend"
      " goto if inline int long mutable namespace new noexcept not not_eq nullptr operator or or_eq private"
      " protected public register reinterpret_cast requires return short signed sizeof static static_assert"
      " static_cast struct switch template this thread_local throw true try typedef typeid typename union"
      " unsigned using virtual void volatile wchar_t while xor xor_eq std bdd ";
  return keywords.find(" " + s + " ") != std::string::npos;
}

// C's keywords beyond C++'s, and the standard library's macros and functions a header of tables may
// meet (a namespace or macro prefix of those names breaks the translation unit that includes both).
bool is_c_name(const std::string& s) {
  static const std::string names =
      " restrict assert errno offsetof setjmp longjmp va_arg va_copy va_end va_start main printf malloc free"
      " memcpy memset abs exit NULL EOF stdin stdout stderr ";
  return names.find(" " + s + " ") != std::string::npos;
}

std::string upper(const std::string& s) {
  std::string o;
  for (const char c : s) o += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return o;
}

// bdd.h's names are bdd_ or BDD_ and one of these words, then more: a name under one of them could
// collide with it (bdd_bad: q_hat.h's BDD_BAD_GAMMA is a bdd.h enumerator; bdd_status: a namespace of a
// bdd.h type's name). Other names under bdd_ cannot (bdd_export, the default; bdd_firmware_q):
// tests/sim/cli.cmake derives every colliding name from bdd.h itself and checks that train refuses it.
bool collides_with_bdd_h(const std::string& ns) {
  static const char* const words[] = {"alarm",    "arithmetic", "bad",       "calibration", "c",          "count",
                                      "detector", "dev",        "deviation", "epoch",       "f32",        "f64",
                                      "handle",   "misaligned", "mode",      "no",          "not",        "object",
                                      "ok",       "paper",      "q16",       "reward",      "sequential", "snapshot",
                                      "status",   "storage",    "verdict",   "version"};
  std::string lower;
  for (const char c : ns) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "bdd") return true;
  if (lower.compare(0, 4, "bdd_") != 0) return false;
  for (const char* w : words) {
    const std::string word = w;
    if (lower.compare(4, word.size(), word) == 0 &&
        (lower.size() == 4 + word.size() || lower[4 + word.size()] == '_')) {
      return true;
    }
  }
  return false;
}

// What bdd::detector's configure_from_double and configure_from_raw refuse, for the exported tables.
bool exportable_configuration(const q_table& q, double gamma, double epsilon_bar, std::string& refusal) {
  if (!std::isfinite(epsilon_bar) || epsilon_bar < 0) {
    refusal = "epsilon_bar = " + num(epsilon_bar) + " is not a finite non-negative number";
    return false;
  }
  using traits = bdd::numeric_traits<bdd::q16_16>;
  const double bound = (1 + gamma) * epsilon_bar;
  if (!traits::accepts(traits::from_double(bound)) || traits::largest_threshold() < traits::from_double(bound)) {
    refusal = "the bound (1 + gamma) * epsilon_bar = " + num(bound) + " is above what a Q16.16 detector takes (" +
              num(traits::to_double(traits::largest_threshold())) + ")";
    return false;
  }
  for (const double v : q.values) {
    if (!std::isfinite(v) || !traits::accepts(traits::from_double(v))) {
      refusal = "a Q-hat entry " + num(v) + " does not fit Q16.16 (|v| < 32768)";
      return false;
    }
  }
  return true;
}

}  // namespace

int cmd_train(int argc, char** argv) {
  const auto parsed = experiment_command(argc, argv, {"namespace"}, help::train,
                                         {{"detect-steps", "attack", "arith", "mode", "alpha", "sigma", "epoch-length",
                                           "adversary-episodes", "detect-explore"},
                                          "it trains the agent and exports Q-hat; nothing is detected"});
  if (!parsed) return 0;  // --help
  const args& a = *parsed;
  experiment_config c = read_config(a);
  c.agent_episodes = a.one_of_list("agent-episodes", 5);
  const std::string ns = a.text("namespace", "bdd_export");
  if (ns.empty() || !(std::isalpha(static_cast<unsigned char>(ns[0])) || ns[0] == '_') ||
      ns.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos) {
    throw usage_error{"--namespace '" + cli::shown(ns) + "': expected a C++ identifier"};
  }
  if (is_cpp_keyword(ns) || ns.find("__") != std::string::npos || ns[0] == '_') {
    throw usage_error{"--namespace '" + ns + "': a C++ keyword or a name reserved to the implementation"};
  }
  if (is_c_name(ns) || (ns.size() >= 2 && ns.compare(ns.size() - 2, 2, "_t") == 0)) {
    throw usage_error{"--namespace '" + ns +
                      "': a name of C's (a keyword, a standard macro or function, or a type: *_t is reserved)"};
  }
  if (collides_with_bdd_h(ns)) {
    throw usage_error{"--namespace '" + ns + "': a name under one of bdd.h's own (bdd_<word>_..., BDD_<WORD>_...): " +
                      "q_hat.h's " + upper(ns) + "_* names or the namespace could collide with them"};
  }
  const finite_mdp mdp = make_mdp(c);
  const optimal_values opt = value_iteration(mdp);
  const plant truth(mdp, c.walk);
  // The same agent as trial 0 of the experiment with this seed.
  q_learner learner(truth, c.training_exploration, c.noise, agent_stream(c.seed, 0));
  learner.record_history(c.epsilon_bar.type == epsilon_bar_policy::kind::bootstrap);
  learner.train(c.agent_episodes);
  q_table q{mdp.states, mdp.actions, learner.q()};
  const double epsilon = q_error(q.values, opt);
  const double eps_bar = epsilon_bar_for(c, learner, epsilon, 0);
  // The header must configure a detector: refuse what bdd::detector would (in double, and in the
  // Q16.16 tables it carries) rather than export a file that does not work.
  {
    std::string refusal;
    if (!exportable_configuration(q, mdp.gamma, eps_bar, refusal)) {
      throw usage_error{"the trained configuration cannot be exported (--epsilon-bar " + a.text("epsilon-bar", "true") +
                        "): " + refusal};
    }
  }
  write_or_throw(out_path(a, "q_hat.csv"), format_q_table(q));
  const std::string provenance = "agent_episodes=" + std::to_string(c.agent_episodes) +
                                 " seed=" + std::to_string(c.seed) + " " + describe_plant(c) +
                                 " epsilon=" + num(epsilon);
  write_or_throw(out_path(a, "q_hat.hpp"), format_firmware_header(q, mdp.gamma, eps_bar, ns, provenance));
  write_or_throw(out_path(a, "q_hat.h"), format_firmware_c_header(q, mdp.gamma, eps_bar, ns, provenance));
  std::printf("epsilon=%.9g epsilon_bar=%.9g bound=%.9g gamma=%.9g\n", epsilon, eps_bar, (1 + mdp.gamma) * eps_bar,
              mdp.gamma);
  return 0;
}

}  // namespace cli
