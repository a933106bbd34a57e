// SPDX-License-Identifier: MIT
// bdd/sim/mdp_file.hpp -- a finite MDP as a plain-text file ("# bdd MDP v1"), read strictly.
//
//   # bdd MDP v1
//   states 6
//   actions 2
//   gamma 0.6
//   absorbing 5          # optional: states where every action stays
//   # x,u,x_next,probability,reward
//   0,0,0,0.9,0.0
//   0,0,1,0.1,0.5
//
// '#' starts a comment anywhere on a line. The first line is the format tag. states, actions and
// gamma come before the first row, each once. A row gives P(x_next|x,u) and r(x,u,x_next); every
// (x,u) of a non-absorbing state has rows summing to 1 within 1e-9. A row may have probability 0:
// it only sets the reward of a transition that cannot happen, which matters where a learned P-hat
// puts mass on it (an adversary's estimate of a pair it never saw is uniform). A transition without a
// row has reward 0. An absorbing state stays under every action; its rows, if any, are the
// self-loop with probability 1 (to set its reward) or probability-0 rows.
#ifndef BDD_SIM_MDP_FILE_HPP
#define BDD_SIM_MDP_FILE_HPP

#include <cstddef>
#include <string>

#include "bdd/sim/mdp.hpp"

namespace bdd::sim {

/// The largest MDP a file may describe. The model is sparse (a pair's listed successors), so what
/// bounds it is the pairs -- 2^24, the run-time-shaped detector's cells (bdd::max_dynamic_cells) --
/// and the rows: 2^26 listed transitions (about 1.6 GB of model and walk tables at 24 B a row).
inline constexpr std::size_t max_mdp_states = std::size_t{1} << 24, max_mdp_actions = 256;
inline constexpr std::size_t max_mdp_cells = std::size_t{1} << 24;
inline constexpr std::size_t max_mdp_rows = std::size_t{1} << 26;

/// The largest |reward| a file may give: far beyond what a Q16.16 detector holds, small enough
/// that value iteration cannot overflow.
inline constexpr double max_mdp_reward = 1e6;

/// Parses the text of an MDP file called `name` (used in messages). False with "name:line: problem"
/// on anything malformed; `out` is then unchanged.
bool parse_mdp(const std::string& text, const std::string& name, finite_mdp& out, std::string& error);
bool read_mdp_file(const std::string& path, finite_mdp& out, std::string& error);
/// The file for an MDP: every listed transition, numbers with 17 significant digits, so that
/// parse_mdp(format_mdp(m)) gives m bit for bit, its listing included.
std::string format_mdp(const finite_mdp& mdp, const std::string& comment);

}  // namespace bdd::sim

#endif  // BDD_SIM_MDP_FILE_HPP
