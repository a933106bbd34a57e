// SPDX-License-Identifier: MIT
// examples/bdd-sim/commands.hpp -- the subcommands that live in files of their own.
#ifndef BDD_SIM_COMMANDS_HPP
#define BDD_SIM_COMMANDS_HPP

namespace cli {
/// bdd-sim snapshot FILE: decodes a detector's snapshot (examples/bdd-sim/snapshot.cpp).
int cmd_snapshot(int argc, char** argv);
}  // namespace cli

#endif
