// SPDX-License-Identifier: MIT
// bdd/sim/enum_names.hpp -- an option's values and their names in one table, so that printing a
// value and parsing a name read the same entries and cannot disagree.
#ifndef BDD_SIM_ENUM_NAMES_HPP
#define BDD_SIM_ENUM_NAMES_HPP

#include <cstddef>
#include <string>

namespace bdd::sim {

template <typename Enum>
struct enum_name {
  Enum value;
  const char* name;
};

/// The name of `value` in the table; "?" for a value the table does not list.
template <typename Enum, std::size_t N>
const char* name_in(const enum_name<Enum> (&names)[N], Enum value) {
  for (const enum_name<Enum>& n : names) {
    if (n.value == value) return n.name;
  }
  return "?";
}

/// The value named `text` exactly; false (and `out` unchanged) for a name the table does not list.
template <typename Enum, std::size_t N>
bool value_in(const enum_name<Enum> (&names)[N], const std::string& text, Enum& out) {
  for (const enum_name<Enum>& n : names) {
    if (text == n.name) {
      out = n.value;
      return true;
    }
  }
  return false;
}

}  // namespace bdd::sim

#endif  // BDD_SIM_ENUM_NAMES_HPP
