// SPDX-License-Identifier: MIT
// examples/bdd-sim/commands.hpp -- the subcommands, one file each (examples/bdd-sim/NAME.cpp).
#ifndef BDD_SIM_COMMANDS_HPP
#define BDD_SIM_COMMANDS_HPP

namespace cli {
int cmd_single(int argc, char** argv);
int cmd_heatmap(int argc, char** argv);
int cmd_merge(int argc, char** argv);
int cmd_theory(int argc, char** argv);
int cmd_delay(int argc, char** argv);
int cmd_roc(int argc, char** argv);
int cmd_min_samples(int argc, char** argv);
int cmd_epsilon(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_train(int argc, char** argv);
/// bdd-sim snapshot FILE: decodes a detector's snapshot (examples/bdd-sim/snapshot.cpp).
int cmd_snapshot(int argc, char** argv);
int cmd_mdp(int argc, char** argv);
}  // namespace cli

#endif
