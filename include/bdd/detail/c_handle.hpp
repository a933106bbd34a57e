// SPDX-License-Identifier: MIT
// bdd/detail/c_handle.hpp -- what every family of the C interface (bdd.h) shares: a C value's Value,
// the options, and a handle -- the buffer's tag, checked before the C++ object in it is reached, and
// the functions whose signature is the same in every family. bdd/c_api.hpp (the tabular families)
// and bdd/c_deviation_api.hpp (the deviation families) define the C functions on it.
#ifndef BDD_DETAIL_C_HANDLE_HPP
#define BDD_DETAIL_C_HANDLE_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/bdd.h"
#include "bdd/config.hpp"
#include "bdd/extents.hpp"
#include "bdd/fixed.hpp"
#include "bdd/numeric.hpp"
#include "bdd/snapshot.hpp"
#include "bdd/status.hpp"
#include "bdd/threshold.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {

// The C reward of a Value: the raw integer for fixed point, the number itself for floating types.
template <typename Value>
struct c_reward {
  using type = Value;
  static constexpr Value to_value(Value r) noexcept { return r; }
};
template <int F, typename Storage>
struct c_reward<fixed<F, Storage>> {
  using type = Storage;
  static constexpr fixed<F, Storage> to_value(Storage r) noexcept { return fixed<F, Storage>::from_raw(r); }
};

template <typename Options>
Options c_options(const bdd_sequential_options* o) noexcept {
  Options options{};
  if constexpr (std::is_same_v<Options, sequential_options>) {
    if (o != nullptr) options = sequential_options{o->alpha, o->sigma, o->rho_samples};
  }
  (void)o;
  return options;
}

template <typename Value>
double c_double(Value v) noexcept {
  return numeric_traits<Value>::to_double(v);
}
template <typename Value>
std::int32_t c_raw(Value v) noexcept {
  return v.raw();
}

template <typename Detector>
struct c_epoch : std::false_type {};
template <std::size_t S, std::size_t A, typename V>
struct c_epoch<epoch_detector<S, A, V>> : std::true_type {};
template <typename Detector>
constexpr bool c_is_epoch = c_epoch<Detector>::value;

// A handle of one family: its detector type, its number (in the tag), the bound bdd.h gives its
// object, and the C type its functions take (bdd_detector, or bdd_deviation_detector).
template <typename Detector, std::uint32_t Family, std::size_t ObjectBound, typename Handle>
struct c_handle {
  using value_type = typename Detector::value_type;
  static constexpr std::uint32_t tag_seed = 0xBDDC0DE0u ^ (Family << 24);
  static constexpr std::size_t object_at = BDD_HANDLE_BYTES;  // after the header
  static constexpr std::size_t tables_at = object_at + (sizeof(Detector) + 7) / 8 * 8;
  static_assert(sizeof(Detector) <= ObjectBound, "bdd.h's BDD_OBJECT_BYTES_ is too small for this target");
  // Where bdd.h names the target's layout, its storage macros are exact: the object's size must be it.
  static_assert(!BDD_OBJECT_BYTES_EXACT_ || sizeof(Detector) == ObjectBound,
                "bdd.h's BDD_OBJECT_BYTES_ is not this target's object size");
  static_assert(alignof(Detector) <= 8 && storage_alignment <= 8, "the buffer is aligned to 8");

  // The header a buffer at this address holds: the family with the address's low half, the family,
  // the address's high half (0 on a 32-bit target), 0. The whole address is compared, so that a copy
  // elsewhere is refused wherever it lies (a tag of folded halves admits copies whose halves XOR alike).
  static std::uint64_t address_of(const void* d) noexcept {
    return static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(d));
  }
  static std::uint32_t tag_for(const void* d) noexcept { return tag_seed ^ static_cast<std::uint32_t>(address_of(d)); }
  static std::uint32_t high_half(const void* d) noexcept { return static_cast<std::uint32_t>(address_of(d) >> 32); }
  // Whether d is a buffer init accepted for this family. Its alignment is checked before anything is
  // read (a misaligned load faults on ARMv6-M); then the header's first 12 bytes are read, so a
  // handle must point to at least BDD_HANDLE_BYTES (bdd.h) readable bytes, which nothing can check.
  static bool ours(const Handle* d) noexcept {
    if (d == nullptr || reinterpret_cast<std::uintptr_t>(d) % 8 != 0) return false;
    const auto* h = reinterpret_cast<const std::uint32_t*>(d);
    return h[0] == tag_for(d) && h[1] == Family && h[2] == high_half(d);
  }
  static Detector* object(Handle* d) noexcept {
    if (!ours(d)) return nullptr;
    return reinterpret_cast<Detector*>(reinterpret_cast<unsigned char*>(d) + object_at);
  }
  static const Detector* object(const Handle* d) noexcept {
    if (!ours(d)) return nullptr;
    return reinterpret_cast<const Detector*>(reinterpret_cast<const unsigned char*>(d) + object_at);
  }
  // Every check before anything is written: a refusal changes nothing. `need` is the family's exact
  // buffer (0: a shape it refuses); `init_object(o, tables, bytes)` gives the object its storage.
  template <typename InitObject>
  static bdd_status init_handle(Handle* d, std::size_t bytes, std::size_t need, InitObject init_object) noexcept {
    if (need == 0) return BDD_BAD_SHAPE;
    if (d == nullptr) return BDD_NO_STORAGE;
    if (reinterpret_cast<std::uintptr_t>(d) % 8 != 0) return BDD_MISALIGNED_STORAGE;
    if (bytes < need) return BDD_STORAGE_TOO_SMALL;
    auto* base = reinterpret_cast<unsigned char*>(d);
    auto* o = new (placement_tag{}, base + object_at) Detector();
    if (init_object(*o, base + tables_at, bytes - tables_at) != storage_status::ok) return BDD_BAD_SHAPE;
    const std::uint32_t words[4] = {tag_for(d), Family, high_half(d), 0};
    for (std::size_t k = 0; k < 4; ++k) new (placement_tag{}, base + 4 * k) std::uint32_t{words[k]};
    return BDD_OK;
  }
  // The functions every family shares, on its own handle type.
  // Fail closed: a buffer that is not a detector of this family, and a detector not configured, read
  // as breached.
  static bool breached(const Handle* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr || m->breached();
  }
  static bdd_status reset(Handle* d) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_NOT_INITIALISED;
    m->reset();
    return BDD_OK;
  }
  // configuration(): BDD_OK once configured; before, BDD_NOT_CONFIGURED or why the last configure
  // was refused (a buffer init has not accepted: BDD_NOT_INITIALISED).
  static bdd_status configuration(const Handle* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr ? BDD_NOT_INITIALISED : static_cast<bdd_status>(m->configuration());
  }
  static std::uint64_t samples(const Handle* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr ? 0 : m->samples();
  }
  // A reason from C is any int: one that names no bdd::status counts nothing (cast straight to the
  // uint8_t-based bdd::status, 257 would wrap to bad_state).
  static std::uint32_t rejections(const Handle* d, int reason) noexcept {
    const Detector* m = object(d);
    if (m == nullptr || reason < 0 || reason >= static_cast<int>(status_count)) return 0;
    return m->rejections(static_cast<status>(reason));
  }
  static std::size_t snapshot_size(const Handle* d) noexcept {
    const Detector* m = object(d);
    return m == nullptr ? 0 : bdd::snapshot_size(*m);  // (the library's, not this member)
  }
  static bdd_snapshot_status save(const Handle* d, std::uint8_t* buffer, std::size_t capacity) noexcept {
    const Detector* m = object(d);
    if (m == nullptr) return BDD_SNAPSHOT_NOT_CONFIGURED;
    return static_cast<bdd_snapshot_status>(save_snapshot(*m, buffer, capacity));
  }
  static bdd_snapshot_status restore(Handle* d, const std::uint8_t* data, std::size_t size) noexcept {
    Detector* m = object(d);
    if (m == nullptr) return BDD_SNAPSHOT_NOT_CONFIGURED;
    return static_cast<bdd_snapshot_status>(restore_snapshot(*m, data, size));
  }
};
}  // namespace detail
BDD_NAMESPACE_END

// The statuses of bdd.h are bdd::status's, value for value.
static_assert(static_cast<int>(BDD_BAD_MIN_SAMPLES) == static_cast<int>(bdd::status::bad_min_samples) &&
                  static_cast<int>(BDD_NOT_CONFIGURED) == static_cast<int>(bdd::status::not_configured) &&
                  static_cast<int>(BDD_BAD_THRESHOLD_OPTIONS) == static_cast<int>(bdd::status::bad_threshold_options) &&
                  static_cast<int>(BDD_BAD_EPOCH_LENGTH) == static_cast<int>(bdd::status::bad_epoch_length) &&
                  static_cast<int>(BDD_TOO_FEW_SAMPLES) == static_cast<int>(bdd::status::too_few_samples) &&
                  BDD_TOO_FEW_SAMPLES + 1 == bdd::status_count && BDD_BAD_SHAPE > bdd::status_count,
              "bdd.h's bdd_status must match bdd::status");
static_assert(static_cast<int>(BDD_SNAPSHOT_BAD_CONTENTS) == static_cast<int>(bdd::snapshot_status::bad_contents) &&
                  static_cast<int>(BDD_SNAPSHOT_OTHER_CONFIGURATION) ==
                      static_cast<int>(bdd::snapshot_status::other_configuration) &&
                  static_cast<int>(BDD_SNAPSHOT_BUFFER_TOO_SMALL) ==
                      static_cast<int>(bdd::snapshot_status::buffer_too_small),
              "bdd.h's bdd_snapshot_status must match bdd::snapshot_status");

#endif  // BDD_DETAIL_C_HANDLE_HPP
