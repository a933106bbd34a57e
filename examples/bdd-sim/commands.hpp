// SPDX-License-Identifier: MIT
// examples/bdd-sim/commands.hpp -- the subcommands, one file each (examples/bdd-sim/NAME.cpp; merge
// in heatmap.cpp). main.cpp's table names each with its summary.
#ifndef BDD_SIM_COMMANDS_HPP
#define BDD_SIM_COMMANDS_HPP

namespace cli {
/// A subcommand: argv[1] is its name; returns the exit status (main() turns a usage_error into 2).
using command = int(int argc, char** argv);
command cmd_single, cmd_heatmap, cmd_merge, cmd_theory, cmd_delay, cmd_roc, cmd_min_samples, cmd_epsilon, cmd_replay,
    cmd_train, cmd_snapshot, cmd_mdp, cmd_lqr, cmd_plant_drift, cmd_cartpole;
}  // namespace cli

#endif
