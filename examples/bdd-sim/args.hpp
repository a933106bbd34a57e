// SPDX-License-Identifier: MIT
// examples/bdd-sim/args.hpp -- a small, strict command-line parser: --flag VALUE pairs, each flag
// known to the subcommand, every value checked; a problem is reported by flag name (exit status 2).
#ifndef BDD_SIM_ARGS_HPP
#define BDD_SIM_ARGS_HPP

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cli {

struct usage_error {
  std::string message;
};

/// A decimal integer of plain digits (no sign, blank, prefix or suffix) that fits 64 bits.
bool parse_decimal(const std::string& text, std::uint64_t& out);
/// Text from the command line or a file as a message may show it: control bytes escaped (\xNN),
/// at most 60 characters (longer: cut, with its length).
std::string shown(const std::string& text);
/// The most values a LIST may expand to (1..10 has 10).
inline constexpr std::size_t max_list_values = 10000;

class args {
 public:
  /// flags: the names this subcommand accepts (without "--"); switches take no value.
  args(int argc, char** argv, int first, const std::vector<std::string>& flags,
       const std::vector<std::string>& switches);

  bool help() const { return help_; }
  bool has(const std::string& flag) const { return values_.count(flag) != 0; }
  bool on(const std::string& sw) const { return switches_.count(sw) != 0; }
  const std::vector<std::string>& positional() const { return positional_; }
  /// Refuses positional arguments (a subcommand that takes none).
  void no_positional() const;
  /// Every flag given and its value, sorted by name, but those in `except`: "name=value\n..." (what
  /// a run's shards must agree on).
  std::string canonical(const std::vector<std::string>& except) const;

  std::string text(const std::string& flag, const std::string& fallback) const;
  std::uint64_t count(const std::string& flag, std::uint64_t fallback, std::uint64_t min = 0,
                      std::uint64_t max = UINT64_MAX) const;
  double real(const std::string& flag, double fallback, double min, double max) const;
  /// "1,2,5" or "1..10" (or "10..100:10" with a step), at most max_list_values values
  std::vector<std::size_t> list(const std::string& flag, const std::vector<std::size_t>& fallback) const;
  /// A flag that takes a LIST elsewhere but one value here: refuses "1,2" or "1..3".
  std::size_t one_of_list(const std::string& flag, std::size_t fallback) const;

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> switches_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace cli

#endif
