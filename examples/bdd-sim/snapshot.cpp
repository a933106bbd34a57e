// SPDX-License-Identifier: MIT
// bdd-sim snapshot FILE: what a snapshot holds, whichever target wrote it.
#include <bdd/sim/snapshot_file.hpp>
#include <cstdio>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "help_texts.hpp"

namespace cli {

int cmd_snapshot(int argc, char** argv) {
  args a(argc, argv, 2, {}, {});
  if (a.help()) {
    std::fputs(help::snapshot, stdout);
    return 0;
  }
  if (a.positional().size() != 1) throw usage_error{"expected one snapshot FILE"};
  const std::string& path = a.positional().front();
  std::vector<std::uint8_t> bytes;
  std::string text, error;
  if (!bdd::sim::read_binary_file(path, bdd::sim::max_snapshot_file_bytes, bytes, error) ||
      !bdd::sim::describe_snapshot(bytes, path, text, error)) {
    throw usage_error{error};
  }
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace cli
