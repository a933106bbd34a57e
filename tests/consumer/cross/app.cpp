// SPDX-License-Identifier: MIT
// A consumer's firmware: its own reset handler and vector table, bdd's detector in the loop.
#include <bdd/detector.hpp>
#include <cstddef>

namespace {
bdd::detector<3, 2, bdd::q16_16> monitor;
const double q_hat[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};
}  // namespace

// GCC may call these for any loop or copy, freestanding or not; an image without a C library supplies them.
extern "C" void* memset(void* dst, int value, std::size_t n) {
  auto* d = static_cast<volatile unsigned char*>(dst);
  while (n--) *d++ = static_cast<unsigned char>(value);
  return dst;
}
extern "C" void* memcpy(void* dst, const void* src, std::size_t n) {
  auto* d = static_cast<volatile unsigned char*>(dst);
  const auto* s = static_cast<const unsigned char*>(src);
  while (n--) *d++ = *s++;
  return dst;
}

extern "C" [[noreturn]] void app_reset() {
  monitor.configure_from_double(q_hat, 0.4, 0.2, 30);
  for (unsigned k = 0;; ++k) {
    (void)monitor.update(k % 3, 1, bdd::q16_16(3), (k + 1) % 3);
    if (monitor.breached()) monitor.reset();
  }
}
extern "C" __attribute__((section(".app_vectors"), used)) void (*const app_vector_table[2])() = {
    reinterpret_cast<void (*)()>(0x20004000), app_reset};
