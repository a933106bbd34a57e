// SPDX-License-Identifier: MIT
// bdd/config.hpp -- version, compiler feature detection and the user configuration macros.
//
// Every feature macro here is always defined, to 0 or 1, so code tests `#if BDD_X` and never a
// double negative (the ETL convention). Nothing in this header changes numeric behaviour: rounding
// and saturation are properties of the arithmetic types (fixed.hpp, numeric.hpp), never of a macro.
#ifndef BDD_CONFIG_HPP
#define BDD_CONFIG_HPP

#include "bdd/layout.h"   // BDD_FOLD_CAP_INTO_T_C, BDD_FIXED_SUMS_RETURNS
#include "bdd/version.h"  // BDD_VERSION_MAJOR, _MINOR, _PATCH, _STRING

#if __cplusplus < 201703L && !(defined(_MSVC_LANG) && _MSVC_LANG >= 201703L)
#error "bdd needs C++17 or later"
#endif

// __builtin_bit_cast is what makes the float classification below constexpr without <cstring>.
#if defined(__has_builtin)
#if __has_builtin(__builtin_bit_cast)
#define BDD_HAS_BUILTIN_BIT_CAST 1
#endif
#endif
#ifndef BDD_HAS_BUILTIN_BIT_CAST
#define BDD_HAS_BUILTIN_BIT_CAST 0
#endif

// Rejections are rare; keeping their bookkeeping out of line keeps update() short.
#if defined(__GNUC__) || defined(__clang__)
#define BDD_COLD __attribute__((cold, noinline))
// Tells the optimiser an invariant the class maintains; costs no instruction.
#define BDD_ASSUME(cond)                  \
  do {                                    \
    if (!(cond)) __builtin_unreachable(); \
  } while (0)
#define BDD_LIKELY(x) __builtin_expect(!!(x), 1)
#define BDD_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define BDD_COLD
#define BDD_ASSUME(cond) ((void)0)
#define BDD_LIKELY(x) (x)
#define BDD_UNLIKELY(x) (x)
#endif

// Makes the optimiser read x from memory again after this point; emits no instruction. x86-64 only:
// there it lets GCC increment a counter in memory (add $1, mem) when a rare path reads it later,
// instead of keeping the new value in a register (load, add, store). Targets without memory-operand
// arithmetic gain nothing and would pay reloads, so it is a no-op there.
//
// BDD_OPAQUE(x), for a variable in a register: from this point the optimiser no longer knows x's
// value, so it cannot reuse what it computed from x before. Put on a rare path, it keeps the common
// path from holding such values (addresses formed from an index, say) in registers for the rare one:
// x86-64 addressing takes base + index * scale + offset in the load or store itself.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define BDD_RELOAD(x) __asm__("" : "+m"(x))
#define BDD_OPAQUE(x) __asm__("" : "+r"(x))
#else
#define BDD_RELOAD(x) ((void)0)
#define BDD_OPAQUE(x) ((void)0)
#endif

// The layout macros, BDD_FOLD_CAP_INTO_T_C and BDD_FIXED_SUMS_RETURNS, and their defaults: bdd/layout.h,
// which bdd.h includes too.
// The two layout macros change the layout of detector, epoch_detector and their cells. Everything
// bdd declares lives in an inline namespace named after the layout in use (the way nlohmann/json tags
// its ABI), so two translation units built with different settings do not share one symbol with
// two meanings: a function of one that takes or returns a detector of the other fails to link
// instead of reading the object wrongly. Code names bdd::detector as ever. (A global variable's
// name carries no type in C++: `extern bdd::detector<...> d;` across such units is not caught.)
#if BDD_FOLD_CAP_INTO_T_C && BDD_FIXED_SUMS_RETURNS
#define BDD_LAYOUT_NAMESPACE cap_in_t_c_sums_of_returns
#elif BDD_FOLD_CAP_INTO_T_C
#define BDD_LAYOUT_NAMESPACE cap_in_t_c_sums_of_deviations
#elif BDD_FIXED_SUMS_RETURNS
#define BDD_LAYOUT_NAMESPACE cap_per_cell_sums_of_returns
#else
#define BDD_LAYOUT_NAMESPACE cap_per_cell_sums_of_deviations
#endif
#define BDD_NAMESPACE_BEGIN \
  namespace bdd {           \
  inline namespace BDD_LAYOUT_NAMESPACE {
#define BDD_NAMESPACE_END \
  }                       \
  }

// Kahan summation is destroyed by value-changing floating-point optimisation: under -ffast-math the
// compiler may prove the compensation term is zero and delete it. Refuse to build rather than
// silently lose the accuracy the float detector promises.
#if defined(__FAST_MATH__) && !defined(BDD_ALLOW_FAST_MATH)
#error \
    "bdd: -ffast-math breaks the compensated float accumulator; build bdd code without it \
(or define BDD_ALLOW_FAST_MATH=1 and accept plain float summation accuracy)"
#endif

#endif  // BDD_CONFIG_HPP
