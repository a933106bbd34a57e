// SPDX-License-Identifier: MIT
// bdd/sim/text_fields.hpp -- internal to the option parsers: fields of a SPEC like "async:5000".
#ifndef BDD_SIM_TEXT_FIELDS_HPP
#define BDD_SIM_TEXT_FIELDS_HPP

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace bdd::sim::text_fields {

/// A number as strtod reads it, the whole of `text`, "nan" and "inf" included, an overflow as +-inf
/// (a view: strtod runs on a terminated copy, on the stack when short, so that a file reader parses
/// its fields without an allocation).
inline bool parse_real(std::string_view text, double& out) {
  if (text.empty()) return false;
  char buffer[64];
  std::string long_copy;
  const char* start = buffer;
  if (text.size() < sizeof buffer) {
    text.copy(buffer, text.size());
    buffer[text.size()] = '\0';
  } else {
    long_copy.assign(text);
    start = long_copy.c_str();
  }
  char* end = nullptr;
  out = std::strtod(start, &end);
  return end == start + text.size();
}
/// A finite number, the whole of `text`.
inline bool parse_number(std::string_view text, double& out) { return parse_real(text, out) && std::isfinite(out); }
/// Digits only, at most 18 (no sign, no blank, no base prefix).
inline bool parse_count(std::string_view text, std::uint64_t& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos || text.size() > 18) return false;
  std::uint64_t v = 0;
  for (const char c : text) v = v * 10 + static_cast<std::uint64_t>(c - '0');
  out = v;
  return true;
}
inline std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

/// A SPEC's arguments: the fields after its kind ("async:5000" -> {"5000"}).
using spec_args = std::vector<std::string>;

/// One form a SPEC can take: its name (the text before the first ':'), the kind it selects (T's
/// `type`), how many arguments follow, and what reads them into the value (nullptr: none follow;
/// false: an argument is not valid). `invalid` is the message for arguments read() refuses;
/// nullptr: the parser's `expected`.
template <typename T>
struct spec_form {
  const char* name;
  decltype(T::type) kind;
  std::size_t min_args = 0, max_args = 0;
  bool (*read)(const spec_args& args, T& value) = nullptr;
  const char* invalid = nullptr;
};

/// Reads `text` as the first of `forms` whose name and argument count it has. On success writes
/// `out`; otherwise sets `error` to "FLAG 'TEXT': <why>" and leaves `out` as it was.
template <typename T>
bool parse_spec(const char* flag, const std::string& text, std::initializer_list<spec_form<T>> forms,
                const char* expected, T& out, std::string& error) {
  spec_args args = split(text, ':');
  const std::string name = args.front();
  args.erase(args.begin());
  const char* why = expected;
  for (const spec_form<T>& form : forms) {
    if (name != form.name || args.size() < form.min_args || args.size() > form.max_args) continue;
    T value{};
    value.type = form.kind;
    if (form.read == nullptr || form.read(args, value)) {
      out = value;
      return true;
    }
    if (form.invalid != nullptr) why = form.invalid;
    break;
  }
  error = std::string(flag) + " '" + text + "': " + why;
  return false;
}

}  // namespace bdd::sim::text_fields

#endif
