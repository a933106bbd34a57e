// SPDX-License-Identifier: MIT
// bdd/extents.hpp -- a detector's shape, fixed at compile time or given at run time, and the
// caller-owned storage a run-time shape lives in.
//
// bdd::detector<11, 3, q16_16> has its shape in its type: its tables are arrays inside the object,
// every extent is a constant, and nothing here costs a byte or an instruction. With both extents
// bdd::dynamic_extent (bdd::dynamic_detector<Value>) the shape is given to init() together with a
// buffer the caller owns, and the tables are carved from that buffer: one compiled detector serves
// every shape, and the buffer goes where the caller puts it (.bss, a linker section, the heap).
// The two are one implementation -- the same member functions read the extents and index the tables
// -- so that they give the same verdicts, alarms and snapshot bytes; tests/dynamic_extents.cpp
// checks it on random streams in every mode and arithmetic.
//
// Storage contract (dynamic extents): init(states, actions, storage, bytes) needs bytes >=
// storage_bytes(states, actions) and storage aligned to storage_alignment; it writes every byte it
// uses (the tables start as zeros: an unconfigured detector), so the buffer's previous contents never
// matter. A refused init leaves the detector as it was. The detector keeps pointers into the buffer:
// it cannot be copied (a copy would share the tables), and the buffer must outlive it. Before init
// its shape is 0 x 0: configure refuses with not_configured, and update with bad_state.
//
// Tables where the caller keeps them (table_storage::borrowed): the buffer then holds only the cells
// and the warm-up bits, and the detector reads Q-hat and gamma * V-hat in place from the tables a
// configure_from_tables() / configure_from_raw() call gives it -- e.g. the constant raw Q16.16 arrays
// `bdd-sim train` exports, left in flash. Those tables are validated at that call as any configure
// validates, and must then stay unchanged and outlive the configuration (a later configure replaces
// them); the other configure paths, which compute the tables, have nowhere to put them and refuse
// with bad_q_table.
#ifndef BDD_EXTENTS_HPP
#define BDD_EXTENTS_HPP

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "bdd/config.hpp"

BDD_NAMESPACE_BEGIN
namespace detail {
struct placement_tag {};
}  // namespace detail
BDD_NAMESPACE_END

// Placement new without <new> (a freestanding build may lack it), under a tag of bdd's own: it starts
// the lifetime of objects in storage the caller owns (a run-time shape's tables, the C detector).
inline void* operator new(std::size_t, bdd::detail::placement_tag, void* where) noexcept { return where; }

BDD_NAMESPACE_BEGIN

/// An extent given at run time (as std::dynamic_extent is for std::span).
inline constexpr std::size_t dynamic_extent = static_cast<std::size_t>(-1);

/// What init() says of a run-time shape and its buffer.
/// [[nodiscard]]: dropped only with (void), as status.
// (clang-format 14 reads "[[nodiscard]] name : type {" as a bit-field and breaks the body apart)
// clang-format off
enum class [[nodiscard]] storage_status : std::uint8_t {
  ok = 0,
  bad_shape,   ///< no states or no actions, or more than max_dynamic_cells cells
  no_storage,  ///< a null buffer
  misaligned,  ///< the buffer is not aligned to storage_alignment
  too_small,   ///< fewer bytes than storage_bytes(states, actions)
};
// clang-format on

constexpr const char* to_string(storage_status s) noexcept {
  switch (s) {
    case storage_status::ok:
      return "ok";
    case storage_status::bad_shape:
      return "bad_shape";
    case storage_status::no_storage:
      return "no_storage";
    case storage_status::misaligned:
      return "misaligned";
    case storage_status::too_small:
      return "too_small";
  }
  return "unknown";
}

/// Where a run-time detector keeps Q-hat and gamma * V-hat (see the storage contract above).
enum class table_storage : std::uint8_t {
  in_buffer,  ///< copied into the caller's buffer at configure: any configure path
  borrowed,   ///< read where the caller keeps them: configure_from_tables / configure_from_raw only
};

/// The most cells a run-time shape may have: 2^24 (e.g. 65536 states x 256 actions). It keeps every
/// count the compile-time shapes assert statically within its type: a cell index in 32 bits, t_c
/// (cells * max_visits) below 2^63, and a snapshot's length in 32 bits.
inline constexpr std::size_t max_dynamic_cells = std::size_t{1} << 24;

/// The alignment a run-time detector's buffer needs: that of its widest table entry (64-bit sums).
inline constexpr std::size_t storage_alignment = alignof(std::uint64_t) > alignof(double) ? alignof(std::uint64_t)
                                                                                          : alignof(double);

namespace detail {

/// A table of N entries: an array inside the object, or (N dynamic) a pointer into the caller's
/// buffer -- to const entries if ReadOnly (they may be the caller's own, borrowed). Both are
/// indexed as t[i].
template <std::size_t N, typename T, bool ReadOnly>
struct table_of {
  using type = T[N];
};
template <typename T, bool ReadOnly>
struct table_of<dynamic_extent, T, ReadOnly> {
  using type = std::conditional_t<ReadOnly, const T*, T*>;
};
template <std::size_t N, typename T, bool ReadOnly = false>
using table = typename table_of<N, T, ReadOnly>::type;

/// A caller's table given to configure: a reference to an array of the compile-time shape, or a
/// pointer to a run-time shape's entries (row-major: entry (k, j) at k * actions + j).
template <std::size_t Rows, std::size_t Cols, typename T>
struct matrix_arg_of {
  using type = const T (&)[Rows][Cols];
};
template <typename T>
struct matrix_arg_of<dynamic_extent, dynamic_extent, T> {
  using type = const T*;
};
template <std::size_t Rows, std::size_t Cols, typename T>
using matrix_arg = typename matrix_arg_of<Rows, Cols, T>::type;
template <std::size_t N, typename T>
struct vector_arg_of {
  using type = const T (&)[N];
};
template <typename T>
struct vector_arg_of<dynamic_extent, T> {
  using type = const T*;
};
template <std::size_t N, typename T>
using vector_arg = typename vector_arg_of<N, T>::type;
/// Entry (k, j) of either (the type decides: an array of arrays, or a pointer to the entries).
template <typename Table>
constexpr decltype(auto) entry(const Table& m, std::size_t k, std::size_t j, std::size_t cols) noexcept {
  if constexpr (std::is_pointer_v<Table>) {
    return m[k * cols + j];
  } else {
    (void)cols;
    return m[k][j];
  }
}
/// Whether a caller's table can be read: an array always; a pointer when it is not null.
template <typename Table>
constexpr bool readable(const Table& t) noexcept {
  if constexpr (std::is_pointer_v<Table>) {
    return t != nullptr;
  } else {
    return true;
  }
}

/// The number of entries N stands for, or `dynamic` when N is dynamic_extent.
constexpr std::size_t extent_or(std::size_t n, std::size_t dynamic) noexcept {
  return n == dynamic_extent ? dynamic : n;
}

/// The shape of a detector. Compile-time: constants, no storage (an empty base class). The prune
/// factor is Algorithm 1's 2 * States * Actions (a cell is kept iff prune_factor * T > t_c);
/// max_samples the largest t_c: every cell at VisitLimit, the visits a cell counts at most (0 for
/// an object that keeps no such count).
template <std::size_t States, std::size_t Actions, std::uint64_t VisitLimit = 0>
struct extents {
  static_assert((States == dynamic_extent) == (Actions == dynamic_extent),
                "both extents are given at compile time, or both at run time (dynamic_extent)");
  static_assert(States >= 1 && Actions >= 1, "a shape needs at least one state and one action");
  static_assert(States <= static_cast<std::size_t>(-1) / Actions, "States * Actions overflows");
  static_assert(VisitLimit == 0 || static_cast<std::uint64_t>(States) * Actions <= ~std::uint64_t{0} / 2u / VisitLimit,
                "prune_factor() * the visit limit (and t_c = sum of all visits) must fit in 64 bits");
  static_assert(static_cast<std::uint64_t>(States) * Actions * VisitLimit < (std::uint64_t{1} << 63),
                "t_c (the sum of all visits) stays below 2^63, where the latch's 'never' lies");
  static constexpr std::size_t state_count() noexcept { return States; }
  static constexpr std::size_t action_count() noexcept { return Actions; }
  static constexpr std::size_t cell_count() noexcept { return States * Actions; }
  static constexpr std::uint64_t prune_factor() noexcept { return 2u * static_cast<std::uint64_t>(States) * Actions; }
  static constexpr std::uint64_t max_samples() noexcept {
    return static_cast<std::uint64_t>(States) * Actions * VisitLimit;
  }
};
/// Run time: the counts, set by init(). Not copyable: the object that holds them points into a
/// buffer it does not own.
template <std::uint64_t VisitLimit>
struct extents<dynamic_extent, dynamic_extent, VisitLimit> {
  static_assert(static_cast<std::uint64_t>(max_dynamic_cells) * VisitLimit < (std::uint64_t{1} << 63),
                "a run-time shape's t_c stays below 2^63 too");
  constexpr extents() noexcept = default;
  extents(const extents&) = delete;
  extents& operator=(const extents&) = delete;
  constexpr std::size_t state_count() const noexcept { return states_; }
  constexpr std::size_t action_count() const noexcept { return actions_; }
  constexpr std::size_t cell_count() const noexcept { return cells_; }
  constexpr std::uint64_t prune_factor() const noexcept { return 2u * static_cast<std::uint64_t>(cells_); }
  constexpr std::uint64_t max_samples() const noexcept { return static_cast<std::uint64_t>(cells_) * VisitLimit; }

  /// Whether states x actions is a shape a run-time detector takes.
  static constexpr bool valid(std::size_t states, std::size_t actions) noexcept {
    return states >= 1 && actions >= 1 && states <= max_dynamic_cells && actions <= max_dynamic_cells / states;
  }
  void set(std::size_t states, std::size_t actions) noexcept {
    states_ = states;
    actions_ = actions;
    cells_ = states * actions;
  }

 private:
  std::size_t states_ = 0, actions_ = 0, cells_ = 0;
};

/// Lays tables out in a caller's buffer, each at its type's alignment, in order. Measuring (no
/// buffer) and carving (a buffer) walk the same steps, so that storage_bytes() is exactly what init
/// uses. Carving starts each entry's lifetime as a zero value.
class storage_layout {
 public:
  constexpr explicit storage_layout(unsigned char* base = nullptr) noexcept : base_(base) {}
  template <typename T>
  constexpr T* take(std::size_t n) noexcept {
    static_assert(alignof(T) <= storage_alignment, "a table entry more aligned than storage_alignment");
    used_ = (used_ + alignof(T) - 1) / alignof(T) * alignof(T);
    T* first = nullptr;
    if (base_ != nullptr) {
      first = reinterpret_cast<T*>(base_ + used_);
      for (std::size_t k = 0; k < n; ++k) new (placement_tag{}, base_ + used_ + k * sizeof(T)) T{};
    }
    used_ += n * sizeof(T);
    return first;
  }
  constexpr std::size_t used() const noexcept { return used_; }

 private:
  unsigned char* base_;
  std::size_t used_ = 0;
};

/// init()'s checks of a buffer, in order, before anything is written.
inline storage_status check_storage(bool shape_valid, const void* storage, std::size_t bytes,
                                    std::size_t needed) noexcept {
  if (!shape_valid) return storage_status::bad_shape;
  if (storage == nullptr) return storage_status::no_storage;
  if (reinterpret_cast<std::uintptr_t>(storage) % storage_alignment != 0) return storage_status::misaligned;
  if (bytes < needed) return storage_status::too_small;
  return storage_status::ok;
}

}  // namespace detail
BDD_NAMESPACE_END

#endif  // BDD_EXTENTS_HPP
