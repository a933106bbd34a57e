// SPDX-License-Identifier: MIT
// bdd/sim/snapshot_file.hpp -- snapshots (bdd/snapshot.hpp) as files on the host: read one with a
// size limit, and decode any snapshot -- of any shape, Value type and mode, written by any target --
// into key=value lines, without the configuration it was taken under.
#ifndef BDD_SIM_SNAPSHOT_FILE_HPP
#define BDD_SIM_SNAPSHOT_FILE_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bdd::sim {

/// The largest snapshot file read: a 256 x 16 epoch detector's snapshot is about 100 KB.
inline constexpr std::size_t max_snapshot_file_bytes = std::size_t{1} << 24;

/// Reads a whole regular file of at most `limit` bytes; false with a message naming the file.
bool read_binary_file(const std::string& path, std::size_t limit, std::vector<std::uint8_t>& out, std::string& error);

/// Checks the frame (magic, version, length, CRC-32) and decodes the body: the header, each bank's
/// t_c, alarm and visited cells (T, D and D/T), the refusal counts, the epoch detector's position.
/// False with a message if the frame is damaged or the body's length does not fit its header.
bool describe_snapshot(const std::vector<std::uint8_t>& bytes, const std::string& name, std::string& text,
                       std::string& error);

}  // namespace bdd::sim

#endif  // BDD_SIM_SNAPSHOT_FILE_HPP
