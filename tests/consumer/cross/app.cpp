// SPDX-License-Identifier: MIT
// A consumer's firmware: its own reset handler and vector table, bdd's detector in the loop.
#include <bdd/detector.hpp>
#include <bdd/epoch_detector.hpp>
#include <bdd/snapshot.hpp>
#include <cstddef>

namespace {
bdd::detector<3, 2, bdd::q16_16> monitor;
bdd::detector<3, 2, float, bdd::sequential_threshold<float>> sequential;
bdd::epoch_detector<3, 2, bdd::q16_16> epoch;
const double q_hat[3][2] = {{4.0, 5.0}, {6.0, 7.5}, {5.0, 4.5}};
std::uint8_t retained[bdd::snapshot_size<bdd::epoch_detector<3, 2, bdd::q16_16>>()];
}  // namespace

// GCC may call these for any loop or copy, freestanding or not; an image without a C library supplies
// them (built with APP_PROVIDES_NO_C_LIBRARY, run.cmake checks that nothing else is missing).
#if !APP_PROVIDES_NO_C_LIBRARY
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
#endif

extern "C" [[noreturn]] void app_reset() {
  // A refused configuration leaves a monitor that refuses every sample and never alarms: this link
  // test only needs the code, so it goes on; firmware would stop here.
  (void)monitor.configure_from_double(q_hat, 0.4, 0.2, 30);
  (void)sequential.configure_from_double(q_hat, 0.4, 0.2, 0, bdd::sequential_options{});
  (void)epoch.configure_from_double(q_hat, 0.4, 0.2, 100, bdd::sequential_options{});
  (void)bdd::restore_snapshot(epoch, retained, sizeof retained);  // the evidence from before a reset
  for (unsigned k = 0;; ++k) {
    (void)monitor.update(k % 3, 1, bdd::q16_16(3), (k + 1) % 3);
    (void)sequential.update(k % 3, 1, 3.0f, (k + 1) % 3);
    (void)epoch.update(k % 3, 1, bdd::q16_16(3), (k + 1) % 3);
    if (monitor.check().breach || sequential.check().breach || epoch.check().breach) monitor.reset();
    if (k % 1000 == 0) (void)bdd::save_snapshot(epoch, retained, sizeof retained);
  }
}
extern "C" __attribute__((section(".app_vectors"), used)) void (*const app_vector_table[2])() = {
    reinterpret_cast<void (*)()>(0x20004000), app_reset};
