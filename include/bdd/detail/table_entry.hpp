// SPDX-License-Identifier: MIT
// bdd/detail/table_entry.hpp -- how a detector's tables (Q-hat, gamma * V-hat) hold their entries: as Value
// in a compile-time shape's arrays, as Value's raw representation in a run-time shape's storage.
#ifndef BDD_DETAIL_TABLE_ENTRY_HPP
#define BDD_DETAIL_TABLE_ENTRY_HPP

#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/fixed.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// A run-time shape's tables hold Value's raw representation (fixed point: its integer), so that they
// can be a caller's own constant arrays (table_storage::borrowed, read in place).
template <typename Value, bool = is_fixed_v<Value>>
struct raw_entry {
  using type = Value;
  static constexpr Value value(Value e) noexcept { return e; }
  static constexpr Value entry(Value v) noexcept { return v; }
};
template <typename Value>
struct raw_entry<Value, true> {
  using type = typename Value::storage_type;
  static constexpr Value value(type e) noexcept { return Value::from_raw(e); }
  static constexpr type entry(Value v) noexcept { return v.raw(); }
};

// Where the tables a detector writes at configure are: its own arrays (a compile-time shape: nothing
// here, an empty base), or for a run-time shape the part of the caller's buffer they were carved
// from, null when the detector borrows the caller's tables instead.
template <bool Dynamic, typename Entry>
struct table_home {};
template <typename Entry>
struct table_home<true, Entry> {
  Entry* writable = nullptr;
};

// A caller's tables themselves, which a detector that borrows its tables keeps (null where a
// configure call computes or converts them).
template <typename Entry>
struct lent_tables {
  const Entry* q_hat = nullptr;
  const Entry* discounted_value = nullptr;
};

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_DETAIL_TABLE_ENTRY_HPP
