// SPDX-License-Identifier: MIT
// bdd/sim/io.hpp -- the harness's file formats: Q-tables, trajectories, the firmware header.
//
// Readers never throw and never crash on malformed input: they return false with a message that
// names the file, the line and the problem.
#ifndef BDD_SIM_IO_HPP
#define BDD_SIM_IO_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bdd::sim {

struct q_table {
  std::size_t states = 0, actions = 0;
  std::vector<double> values;  // x*actions + u
};

/// The largest table read: 2^16 states x 2^8 actions, 2^24 cells, the run-time-shaped detector's
/// most (a monitor takes more states, of fewer actions: shaped_monitor.hpp). The reader refuses a wider first row
/// before it allocates for it, and a longer table at its first extra row, so what it holds is bounded by that shape
/// (128 MiB of doubles) whatever the file, besides the file's text.
inline constexpr std::size_t max_q_table_states = 65536, max_q_table_actions = 256;

/// States rows x Actions columns of numbers, separated by commas and/or blanks. Blank lines and
/// lines starting with '#' are skipped. Every row must have the same number of columns.
bool read_q_table(const std::string& path, q_table& out, std::string& error);
bool parse_q_table(const std::string& text, const std::string& name, q_table& out, std::string& error);
std::string format_q_table(const q_table& q);

struct transition_record {
  std::size_t x, u, x_next;
  double r;  ///< may be NaN or infinite: the detector, not the reader, refuses those
  std::size_t line;
};
/// One transition per line: x, u, r, x_next. x, u, x_next are non-negative integers below the
/// table's states/actions; r is a number (nan and inf are read as such and left to the detector).
bool read_trajectory(const std::string& path, std::size_t states, std::size_t actions,
                     std::vector<transition_record>& out, std::string& error);
bool parse_trajectory(const std::string& text, const std::string& name, std::size_t states, std::size_t actions,
                      std::vector<transition_record>& out, std::string& error);
std::string format_trajectory(const std::vector<transition_record>& records);

/// A whole regular file of at most `limit` bytes, as it is. False with a message naming the file
/// otherwise (a directory, a device or FIFO, too large, unreadable).
bool read_regular_file(const std::string& path, std::size_t limit, std::string& out, std::string& error);
/// The largest input file read (Q-tables, trajectories, shard files): 1 GiB.
inline constexpr std::size_t max_text_file_bytes = std::size_t{1} << 30;
/// A whole regular file of at most max_text_file_bytes; a leading UTF-8 byte order mark is dropped.
/// False with a message naming the file otherwise (a directory, a device, too large, unreadable).
bool read_text_file(const std::string& path, std::string& out, std::string& error);

/// A C++17 header holding constexpr tables for firmware: Q-hat in double and as Q16.16 raw values,
/// gamma, epsilon_bar and the security bound, in namespace `ns`. Freestanding: <cstddef>/<cstdint>.
std::string format_firmware_header(const q_table& q, double gamma, double epsilon_bar, const std::string& ns,
                                   const std::string& provenance);
/// The same tables for C (C99): macros named PREFIX_... (the prefix upper-cased) -- the shape, gamma,
/// epsilon_bar, the bounds, and the tables as initialisers for arrays the firmware defines.
std::string format_firmware_c_header(const q_table& q, double gamma, double epsilon_bar, const std::string& prefix,
                                     const std::string& provenance);

}  // namespace bdd::sim

#endif  // BDD_SIM_IO_HPP
