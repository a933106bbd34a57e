// SPDX-License-Identifier: MIT
// bdd-sim snapshot FILE: what a snapshot holds, whichever target wrote it.
#include <bdd/sim/snapshot_file.hpp>
#include <cstdio>
#include <string>

#include "args.hpp"
#include "commands.hpp"

namespace cli {

int cmd_snapshot(int argc, char** argv) {
  args a(argc, argv, 2, {}, {});
  if (a.help()) {
    std::printf(
        "usage: bdd-sim snapshot FILE\n"
        "Checks a snapshot of a bdd::detector or bdd::epoch_detector (bdd/snapshot.hpp: magic, version, length,\n"
        "CRC-32) and prints what it holds as key=value lines: the header (kind, mode, Value type, shape,\n"
        "configuration fingerprint), each bank's t_c, latched alarm and visited cells (visits, D, D/T), the\n"
        "refusal counts, and the epoch detector's samples and alarm. Any shape and Value type, from any target:\n"
        "the format is little-endian and does not depend on the build. `bdd-sim replay --resume FILE`\n"
        "continues the stream it holds. Exit status: 0 read, 2 not a readable snapshot.\n");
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
