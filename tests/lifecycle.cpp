// SPDX-License-Identifier: MIT
// tests/lifecycle.cpp -- one lifecycle for every detector type: tabular and deviation, compile-time
// and run-time shape, paper / sequential / epoch, in every Value. Each has the same members where
// they make sense -- init (run-time shape), the configure family, update, breached, alarm, check,
// reset, configured, configuration, rejections, and the snapshot's save and restore -- checked at
// compile time (a type that lacks one, or gives it another result type, does not compile); and
// configuration() says the same thing in every type at run time.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/deviation_detector.hpp>
#include <bdd/deviation_epoch_detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/fixed.hpp>
#include <bdd/snapshot.hpp>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

using bdd::status;

namespace {

// The members every detector has, whatever its front end.
template <typename T>
constexpr bool common_lifecycle() {
  using bdd::snapshot_status;
  static_assert(std::is_same_v<decltype(std::declval<const T&>().breached()), bool>);
  static_assert(std::is_same_v<decltype(std::declval<const T&>().configured()), bool>);
  static_assert(std::is_same_v<decltype(std::declval<const T&>().configuration()), status>);
  static_assert(std::is_same_v<decltype(std::declval<const T&>().rejections(status::bad_state)), std::uint32_t>);
  static_assert(std::is_same_v<decltype(std::declval<T&>().reset()), void>);
  static_assert(!std::is_void_v<decltype(std::declval<const T&>().alarm())>);
  static_assert(!std::is_void_v<decltype(std::declval<const T&>().check().breach)>);
  static_assert(std::is_same_v<decltype(bdd::save_snapshot(std::declval<const T&>(), std::declval<std::uint8_t*>(),
                                                           std::size_t{})),
                               snapshot_status>);
  static_assert(std::is_same_v<decltype(bdd::restore_snapshot(std::declval<T&>(), std::declval<const std::uint8_t*>(),
                                                              std::size_t{})),
                               snapshot_status>);
  return true;
}

// A tabular detector: update(x, u, r, x'), configured from Q-hat (epoch: with W and the options).
template <typename T, bool Epoch>
constexpr bool tabular_lifecycle() {
  using V = typename T::value_type;
  static_assert(common_lifecycle<T>());
  static_assert(
      std::is_same_v<
          decltype(std::declval<T&>().update(std::size_t{}, std::size_t{}, std::declval<V>(), std::size_t{})), status>);
  using q_double = typename T::template matrix<double>;
  if constexpr (Epoch) {
    static_assert(std::is_same_v<decltype(std::declval<T&>().configure_from_double(
                                     std::declval<q_double>(), 0.0, 0.0, std::uint64_t{}, bdd::sequential_options{})),
                                 status>);
  } else {
    static_assert(std::is_same_v<decltype(std::declval<T&>().configure_from_double(std::declval<q_double>(), 0.0, 0.0,
                                                                                   std::uint64_t{})),
                                 status>);
  }
  if constexpr (T::dynamic) {
    static_assert(std::is_same_v<decltype(std::declval<T&>().init(std::size_t{}, std::size_t{}, std::declval<void*>(),
                                                                  std::size_t{})),
                                 bdd::storage_status>);
  }
  return true;
}

// A deviation detector: update(cell, d), configured from the bound (epoch: with W).
template <typename T, bool Epoch, bool Dynamic>
constexpr bool deviation_lifecycle() {
  using V = typename T::value_type;
  static_assert(common_lifecycle<T>());
  static_assert(std::is_same_v<decltype(std::declval<T&>().update(std::size_t{}, std::declval<V>())), status>);
  if constexpr (Epoch) {
    static_assert(std::is_same_v<decltype(std::declval<T&>().configure_from_double(0.0, std::uint64_t{})), status>);
    static_assert(std::is_same_v<decltype(std::declval<T&>().configure(std::declval<V>(), std::uint64_t{})), status>);
  } else {
    static_assert(std::is_same_v<decltype(std::declval<T&>().configure_from_double(0.0, std::uint64_t{})), status>);
    static_assert(std::is_same_v<decltype(std::declval<T&>().configure(std::declval<V>(), std::uint64_t{})), status>);
  }
  if constexpr (Dynamic) {
    static_assert(std::is_same_v<decltype(std::declval<T&>().init(std::size_t{}, std::declval<void*>(), std::size_t{})),
                                 bdd::storage_status>);
  }
  return true;
}

template <typename V>
constexpr bool every_type() {
  using paper = bdd::paper_threshold<V>;
  using sequential = bdd::sequential_threshold<V>;
  static_assert(tabular_lifecycle<bdd::detector<11, 3, V, paper>, false>());
  static_assert(tabular_lifecycle<bdd::detector<11, 3, V, sequential>, false>());
  static_assert(tabular_lifecycle<bdd::dynamic_detector<V, paper>, false>());
  static_assert(tabular_lifecycle<bdd::dynamic_detector<V, sequential>, false>());
  static_assert(tabular_lifecycle<bdd::epoch_detector<11, 3, V>, true>());
  static_assert(tabular_lifecycle<bdd::dynamic_epoch_detector<V>, true>());
  static_assert(deviation_lifecycle<bdd::deviation_detector<33, V, paper>, false, false>());
  static_assert(deviation_lifecycle<bdd::deviation_detector<33, V, sequential>, false, false>());
  static_assert(deviation_lifecycle<bdd::dynamic_deviation_detector<V, paper>, false, true>());
  static_assert(deviation_lifecycle<bdd::dynamic_deviation_detector<V, sequential>, false, true>());
  static_assert(deviation_lifecycle<bdd::deviation_epoch_detector<33, V>, true, false>());
  static_assert(deviation_lifecycle<bdd::dynamic_deviation_epoch_detector<V>, true, true>());
  return true;
}
static_assert(every_type<float>());
static_assert(every_type<double>());
static_assert(every_type<bdd::q16_16>());

}  // namespace

TEST_CASE_TEMPLATE("lifecycle: configuration() of the epoch detectors says what the others say", Value, float, double,
                   bdd::q16_16) {
  // never configured: not_configured; a refusal: its reason; configured: ok, and a later refusal
  // keeps the configuration and ok
  double q[11][3] = {};
  bdd::epoch_detector<11, 3, Value> e;
  CHECK(e.configuration() == status::not_configured);
  CHECK(e.configure_from_double(q, 0.5, 0.1, 0, {}) == status::bad_epoch_length);
  CHECK(e.configuration() == status::bad_epoch_length);
  CHECK(e.configure_from_double(q, 1.5, 0.1, 100, {}) == status::bad_gamma);
  CHECK(e.configuration() == status::bad_gamma);
  REQUIRE(e.configure_from_double(q, 0.5, 0.1, 100, {}) == status::ok);
  CHECK(e.configuration() == status::ok);
  CHECK(e.configure_from_double(q, 0.5, 0.1, 0, {}) == status::bad_epoch_length);
  CHECK(e.configured());
  CHECK(e.configuration() == status::ok);

  bdd::deviation_epoch_detector<33, Value> d;
  CHECK(d.configuration() == status::not_configured);
  CHECK(d.configure_from_double(-1.0, 100) == status::bad_bound);
  CHECK(d.configuration() == status::bad_bound);
  REQUIRE(d.configure_from_double(0.5, 100) == status::ok);
  CHECK(d.configuration() == status::ok);

  // a run-time shape: before init() not_configured, as its configure refuses
  using dynamic_epoch = bdd::dynamic_epoch_detector<Value>;
  dynamic_epoch r;
  CHECK(r.configuration() == status::not_configured);
  std::vector<std::uint64_t> storage((dynamic_epoch::storage_bytes(11, 3) + 7) / 8);
  REQUIRE(r.init(11, 3, storage.data(), storage.size() * 8) == bdd::storage_status::ok);
  CHECK(r.configuration() == status::not_configured);
  CHECK(r.configure_from_double(&q[0][0], 0.5, 0.1, 0, {}) == status::bad_epoch_length);
  CHECK(r.configuration() == status::bad_epoch_length);
  REQUIRE(r.configure_from_double(&q[0][0], 0.5, 0.1, 100, {}) == status::ok);
  CHECK(r.configuration() == status::ok);
  // init() again: unconfigured, the refusal forgotten
  CHECK(r.configure_from_double(&q[0][0], 0.5, 0.1, 0, {}) == status::bad_epoch_length);
  REQUIRE(r.init(11, 3, storage.data(), storage.size() * 8) == bdd::storage_status::ok);
  CHECK(r.configuration() == status::not_configured);
}
