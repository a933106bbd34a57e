// SPDX-License-Identifier: MIT
// bdd/detail/deviation_core_configuration.hpp -- the core's configuration (deviation_core_class.hpp declares it):
// validating the references (Q-hat), the offsets (gamma * V-hat), xi, min_samples and the threshold
// options before anything is written, writing the tables or lending the caller's, and laying a
// run-time shape's storage out. What a front end computes the tables from is its own (the tabular
// detector's Q-hat, gamma and epsilon_bar: detector_class.hpp). None of it runs per sample.
#ifndef BDD_DETAIL_DEVIATION_CORE_CONFIGURATION_HPP
#define BDD_DETAIL_DEVIATION_CORE_CONFIGURATION_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"
#include "bdd/detail/deviation_core_class.hpp"
#include "bdd/detail/float_bits.hpp"
#include "bdd/extents.hpp"
#include "bdd/status.hpp"

BDD_NAMESPACE_BEGIN

// A refusal keeps an earlier configuration, and with it configuration() == ok (which then does not
// read refusal_); on an unconfigured detector configuration() tells why.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline status detail::deviation_core<Rows, Cols, Value, Threshold>::record(status s) noexcept {
  refusal_ = s;
  return s;
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline bool detail::deviation_core<Rows, Cols, Value, Threshold>::borrows_tables() const noexcept {
  if constexpr (dynamic) {
    return this->writable == nullptr && cell_count() != 0;
  } else {
    return false;
  }
}

// ---- the validation and writing every configure path shares ----------------------------------------

// The one place that validates the tables and writes them, for every configure path. gamma * V-hat
// computed from the entries needs no test of its own (gamma in [0, 1]: |gamma * V-hat(k)| <=
// |V-hat(k)|, rounding is monotone, and V-hat(k) is an entry); given as a table, it is tested.
// `lent`: the caller's tables themselves, where a detector that borrows its tables can keep them
// (null where the call computes or converts them: then such a detector refuses, bad_q_table).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <typename Entry, typename Discounted, typename Accept>
inline status detail::deviation_core<Rows, Cols, Value, Threshold>::configure_in_tables(
    Entry q_hat, Discounted discounted_value, Value xi, std::uint64_t min_samples, const threshold_options& options,
    Accept accept, lent_tables lent) noexcept {
  if (borrows_tables() && lent.q_hat == nullptr) return status::bad_q_table;
  if (min_samples > max_samples()) return status::bad_min_samples;
  if (!usable_threshold(xi)) return status::bad_epsilon_bar;
  for (std::size_t k = 0; k < state_count(); ++k) {
    for (std::size_t j = 0; j < action_count(); ++j) {
      if (!traits::accepts(q_hat(k, j))) return status::bad_q_table;
    }
    if (!traits::accepts(discounted_value(k))) return status::bad_q_table;
  }
  Threshold threshold{};
  // Paper mode takes no xi in double: no double arithmetic on this path at all.
  const double xi_in_double = Threshold::prunes ? 0.0 : traits::to_double(xi);
  if (const status s = threshold.build(xi_in_double, cell_count(), options); s != status::ok) return s;
  if (const status s = accept(threshold); s != status::ok) return s;
  if (borrows_tables()) {
    read_in_place(lent);
  } else {
    entry_type* q = writable_q_hat();
    entry_type* v = writable_discounted_value();
    for (std::size_t k = 0; k < state_count(); ++k) {
      for (std::size_t j = 0; j < action_count(); ++j) q[k * action_count() + j] = as_entry(q_hat(k, j));
      v[k] = as_entry(discounted_value(k));
    }
  }
  finish_configuration(xi, min_samples, threshold);
  return status::ok;
}

// Why a caller's tables cannot be read: a run-time shape without storage, or a null table.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <typename... Tables>
inline status detail::deviation_core<Rows, Cols, Value, Threshold>::unreadable(const Tables&... tables) const noexcept {
  if (cell_count() == 0) return status::not_configured;
  return (detail::readable(tables) && ...) ? status::ok : status::bad_q_table;
}

// A run-time shape's storage (extents.hpp), in one order for measuring and carving: the cells,
// Q-hat and gamma * V-hat (one run of entries; none if borrowed), the warm-up bits. With `d`
// (carving) the tables are d's, the cells `bank`'s.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
constexpr void detail::deviation_core<Rows, Cols, Value, Threshold>::lay_out(detail::storage_layout& layout,
                                                                             std::size_t n_states,
                                                                             std::size_t n_actions,
                                                                             table_storage tables, deviation_core* d,
                                                                             bank_type* bank) noexcept {
  const std::size_t n = n_states * n_actions;
  lay_out_bank(layout, n, bank);
  entry_type* q = tables == table_storage::borrowed ? nullptr : layout.take<entry_type>(n + n_states);
  std::uint32_t* bits = layout.take<std::uint32_t>((n + 31) / 32);
  if constexpr (dynamic) {  // (compile-time shapes have arrays, and never call this)
    if (d != nullptr) {
      d->writable = q;  // null: borrowed, until a configuration lends the caller's tables
      d->q_hat_ = q;
      d->discounted_value_ = q != nullptr ? q + n : nullptr;
      d->end_.bits = bits;
    }
  }
}

// The tables as configure writes them: a compile-time shape's arrays, or a run-time shape's run of
// entries in its buffer (not called when the detector borrows its tables).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline typename detail::deviation_core<Rows, Cols, Value, Threshold>::entry_type*
detail::deviation_core<Rows, Cols, Value, Threshold>::writable_q_hat() noexcept {
  if constexpr (dynamic) {
    return this->writable;
  } else {
    return q_hat_;
  }
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline typename detail::deviation_core<Rows, Cols, Value, Threshold>::entry_type*
detail::deviation_core<Rows, Cols, Value, Threshold>::writable_discounted_value() noexcept {
  if constexpr (dynamic) {
    return this->writable + cell_count();
  } else {
    return discounted_value_;
  }
}

// A detector that borrows its tables reads these from now on.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::read_in_place(const lent_tables& lent) noexcept {
  if constexpr (dynamic) {  // (only a run-time shape borrows)
    q_hat_ = lent.q_hat;
    discounted_value_ = lent.discounted_value;
  } else {
    (void)lent;
  }
}

// Whether the tables can be read: always, but for a detector that borrows its tables before its
// first configuration (which update() never reaches: it refuses every sample unconfigured).
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline bool detail::deviation_core<Rows, Cols, Value, Threshold>::has_tables() const noexcept {
  if constexpr (dynamic) {
    return q_hat_ != nullptr;
  } else {
    return true;
  }
}

// The caller's tables a detector that borrows its tables can keep: theirs when they are in the
// representation the detector reads (a run-time shape's raw entries), else none.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <typename Q, typename V>
inline typename detail::deviation_core<Rows, Cols, Value, Threshold>::lent_tables
detail::deviation_core<Rows, Cols, Value, Threshold>::borrowable(const Q& q_hat, const V& discounted_value) noexcept {
  if constexpr (std::is_same_v<Q, const entry_type*> && std::is_same_v<V, const entry_type*>) {
    return {q_hat, discounted_value};
  } else {
    (void)q_hat;
    (void)discounted_value;
    return {};
  }
}

// A bank's cells: the sums, then the counts.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
constexpr void detail::deviation_core<Rows, Cols, Value, Threshold>::lay_out_bank(detail::storage_layout& layout,
                                                                                  std::size_t n,
                                                                                  bank_type* bank) noexcept {
  accumulator_type* sums = layout.take<accumulator_type>(n);
  count_type* visits = layout.take<count_type>(n);
  if constexpr (dynamic) {
    if (bank != nullptr) {
      bank->sums = sums;
      bank->visits = visits;
    }
  }
}

// Every member but the storage's pointers as a default-constructed detector has them: unconfigured.
template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::unconfigure() noexcept {
  visit_limit_ = 0;
  bound_ = Value{};
  min_samples_ = 0;
  refusal_ = status::ok;
  bank_.threshold = Threshold{};
  reset();  // (the storage is zero already; this clears the rest, as unconfigured)
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
inline void detail::deviation_core<Rows, Cols, Value, Threshold>::finish_configuration(
    Value xi, std::uint64_t min_samples, const Threshold& threshold) noexcept {
  bank_.threshold = threshold;
  bound_ = xi;
  min_samples_ = min_samples;
  // It depends on min_samples and the shape alone: one division, here (reset and restore keep it).
  warm_up_kept_above_ = Threshold::kept_above(first_test_at(), prune_factor());
  visit_limit_ = max_visits;
  reset();
}

// ---- a run-time shape's storage ---------------------------------------------------------------

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <bool D, typename>
constexpr std::size_t detail::deviation_core<Rows, Cols, Value, Threshold>::storage_bytes(
    std::size_t n_states, std::size_t n_actions, table_storage tables) noexcept {
  if (!shape::valid(n_states, n_actions)) return 0;
  detail::storage_layout layout;
  lay_out(layout, n_states, n_actions, tables, nullptr, nullptr);
  return layout.used();
}

template <std::size_t Rows, std::size_t Cols, typename Value, typename Threshold>
template <bool D, typename>
inline storage_status detail::deviation_core<Rows, Cols, Value, Threshold>::init(std::size_t n_states,
                                                                                 std::size_t n_actions, void* storage,
                                                                                 std::size_t bytes,
                                                                                 table_storage tables) noexcept {
  const storage_status s = detail::check_storage(shape::valid(n_states, n_actions), storage, bytes,
                                                 storage_bytes(n_states, n_actions, tables));
  if (s != storage_status::ok) return s;
  detail::storage_layout layout{static_cast<unsigned char*>(storage)};
  lay_out(layout, n_states, n_actions, tables, this, &bank_);
  this->set(n_states, n_actions);
  unconfigure();
  return storage_status::ok;
}

BDD_NAMESPACE_END

#endif  // BDD_DETAIL_DEVIATION_CORE_CONFIGURATION_HPP
