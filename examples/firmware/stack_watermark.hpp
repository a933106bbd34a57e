// SPDX-License-Identifier: MIT
// The painted watermark of the stack probes (stack_probe.cpp for the C++ calls, c_stack_probe.cpp for
// the C interface's): the free stack below the caller is filled with a pattern, the call runs from a
// thunk (a function called through a volatile pointer, so that nothing of it is inlined into the
// measuring frame), and the lowest word no longer holding the pattern says how deep it went.
// Each program includes it once.
#ifndef BDD_FIRMWARE_STACK_WATERMARK_HPP
#define BDD_FIRMWARE_STACK_WATERMARK_HPP

#include <cstddef>
#include <cstdint>

extern "C" char __bss_end[];  // the linker scripts': the free stack lies between it and the stack pointer

namespace {

// ---- the watermark -------------------------------------------------------------------------------
constexpr std::uint32_t paint = 0xA55AC33Cu;
constexpr std::size_t deepest = 96 * 1024;  // painted at most this far below the caller (or to .bss)

__attribute__((always_inline)) inline std::uintptr_t stack_pointer() {
  std::uintptr_t sp;
#if defined(__riscv)
  __asm__ volatile("mv %0, sp" : "=r"(sp));
#else
  __asm__ volatile("mov %0, sp" : "=r"(sp));
#endif
  return sp;
}

void (*volatile thunk)();
std::uintptr_t lowest_written;  // the last stack_of()'s deepest word written
std::uintptr_t update_sp;       // the stack pointer where a stream calls update()

// The bytes below this frame's stack pointer that thunk() and its callees wrote. A call that wrote
// all the painted region reports its size, which no bound accepts.
__attribute__((noinline)) std::size_t stack_of(void (*call)()) {
  thunk = call;
  const std::uintptr_t top = stack_pointer() & ~std::uintptr_t{3};
  const std::uintptr_t floor_by_bss = (reinterpret_cast<std::uintptr_t>(__bss_end) + 64 + 3) & ~std::uintptr_t{3};
  const std::uintptr_t low = top - floor_by_bss > deepest ? top - deepest : floor_by_bss;
  for (auto* w = reinterpret_cast<volatile std::uint32_t*>(low); reinterpret_cast<std::uintptr_t>(w) < top; ++w) {
    *w = paint;
  }
  thunk();
  auto* w = reinterpret_cast<volatile std::uint32_t*>(low);
  while (reinterpret_cast<std::uintptr_t>(w) < top && *w == paint) ++w;
  lowest_written = reinterpret_cast<std::uintptr_t>(w);
  return top - lowest_written;
}

}  // namespace

#endif  // BDD_FIRMWARE_STACK_WATERMARK_HPP
