// SPDX-License-Identifier: MIT
// bdd-sim mdp: check an MDP file and say what it holds, or write the paper's random walk as one.
#include <bdd/sim/mdp.hpp>
#include <bdd/sim/mdp_file.hpp>
#include <bdd/sim/policy_walk.hpp>
#include <bdd/sim/shaped_monitor.hpp>
#include <cstdio>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "help_texts.hpp"

namespace cli {

using namespace bdd::sim;

int cmd_mdp(int argc, char** argv) {
  args a(argc, argv, 2, {"reward", "gamma", "out"}, {"random-walk"});
  if (a.help()) {
    std::fputs(help::mdp, stdout);
    return 0;
  }
  if (a.on("random-walk")) {
    a.no_positional();
    random_walk_options o;
    const std::string reward = a.text("reward", "next");
    if (reward != "next" && reward != "current")
      throw usage_error{"--reward '" + shown(reward) + "': expected next or current"};
    o.reward =
        reward == "next" ? random_walk_options::reward_of::next_state : random_walk_options::reward_of::current_state;
    o.gamma = a.real("gamma", 0.4, 0.0, 0.999);
    const std::string text =
        format_mdp(make_random_walk(o),
                   std::string("the paper's random walk (bdd-sim mdp --random-walk): states -5..5 as 0..10,\n"
                               "actions -1/0/+1 as 0..2, kernel 0.05/0.15/0.60/0.15/0.05 around x + u, edges\n"
                               "absorbing, reward ") +
                       (reward == "next" ? "R(x') = 5 - |x'|" : "R(x) = 5 - |x|"));
    if (a.has("out")) {
      write_or_throw(a.text("out", ""), text);
    } else {
      std::fputs(text.c_str(), stdout);
    }
    return 0;
  }
  for (const char* only : {"reward", "gamma", "out"}) {
    if (a.has(only)) throw usage_error{std::string("--") + only + " goes with --random-walk"};
  }
  if (a.positional().size() != 1) throw usage_error{"expected one MDP FILE (or --random-walk)"};
  finite_mdp m;
  std::string error;
  if (!read_mdp_file(a.positional().front(), m, error)) throw usage_error{error};
  const optimal_values opt = value_iteration(m);  // first: a refusal prints nothing on stdout
  if (!opt.converged) throw usage_error{unsolved(a.positional().front(), m, opt)};
  std::string absorbing;
  std::size_t rows = 0;
  for (std::size_t x = 0; x < m.states; ++x) {
    if (m.absorbing[x]) absorbing += (absorbing.empty() ? "" : " ") + std::to_string(x);
  }
  for (const double p : m.transition.probability) rows += p > 0 ? 1 : 0;
  std::printf("states=%zu\nactions=%zu\ngamma=%.17g\nabsorbing=%s\ntransitions=%zu\n", m.states, m.actions, m.gamma,
              absorbing.c_str(), rows);
  std::printf("detector_shape=%s\n",
              has_walk_shape(m) || shape_supported(m.states, m.actions) ? "supported" : "unsupported");
  std::string v;
  for (const double value : opt.v) v += (v.empty() ? "" : ",") + num(value, "%.9g");
  std::printf("v_star=%s\nvalue_iterations=%d\n", v.c_str(), opt.iterations);
  return 0;
}

}  // namespace cli
