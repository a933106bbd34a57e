// SPDX-License-Identifier: MIT
// Minimal bare-metal startup for the emulated Cortex-M boards: a vector table, a reset handler that
// copies .data, zeroes .bss, enables the FPU where there is one, runs static constructors and main(),
// and semihosting to print and to exit with main's status.
#include <cstddef>
#include <cstdint>

extern "C" {
extern std::uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
[[noreturn]] void reset_handler();
[[noreturn]] void fault_handler();
void bdd_semihost_write(const char* text);
[[noreturn]] void bdd_semihost_exit(int status);
[[noreturn]] void bdd_board_reset();

// The compiler may turn loops or aggregate copies into these calls under -nostdlib: provide them.
void* memcpy(void* dst, const void* src, std::size_t n) {
  auto* d = static_cast<volatile unsigned char*>(dst);
  const auto* s = static_cast<const unsigned char*>(src);
  while (n--) *d++ = *s++;
  return dst;
}
void* memset(void* dst, int value, std::size_t n) {
  auto* d = static_cast<volatile unsigned char*>(dst);
  while (n--) *d++ = static_cast<unsigned char>(value);
  return dst;
}
void* memmove(void* dst, const void* src, std::size_t n) {
  auto* d = static_cast<volatile unsigned char*>(dst);
  const auto* s = static_cast<const unsigned char*>(src);
  if (d < s) {
    while (n--) *d++ = *s++;
  } else {
    while (n--) d[n] = s[n];
  }
  return dst;
}
}

namespace {
// ARM semihosting: r0 = operation, r1 = argument block; `bkpt 0xAB` traps into QEMU.
std::uintptr_t semihost(std::uintptr_t op, const void* arg) {
  register std::uintptr_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
}  // namespace

extern "C" void bdd_semihost_write(const char* text) { semihost(0x04, text); }  // SYS_WRITE0

extern "C" [[noreturn]] void bdd_semihost_exit(int status) {
  // SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit: QEMU exits with `status` itself.
  const std::uintptr_t block[2] = {0x20026u, static_cast<std::uintptr_t>(status)};
  semihost(0x20, block);
  for (;;) {
  }
}

// A system reset through the SCB's AIRCR (VECTKEY | SYSRESETREQ): the core restarts at the reset
// vector, RAM keeps its contents. Exits with 4 if the reset does not come.
extern "C" [[noreturn]] void bdd_board_reset() {
  asm volatile("dsb" ::: "memory");
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED0Cu) = 0x05FA0004u;
  asm volatile("dsb" ::: "memory");
  for (volatile int wait = 0; wait < 1000000; ++wait) {
  }
  bdd_semihost_write("the system reset did not happen\n");
  bdd_semihost_exit(4);
}

extern "C" [[noreturn]] void fault_handler() {
  bdd_semihost_write("fault\n");
  bdd_semihost_exit(3);
}

extern "C" [[noreturn]] void reset_handler() {
  volatile std::uint32_t* dst = &__data_start;
  const volatile std::uint32_t* src = &__data_load;
  while (dst < &__data_end) *dst++ = *src++;
  for (volatile std::uint32_t* p = &__bss_start; p < &__bss_end; ++p) *p = 0;
#if defined(__ARM_FP)
  // CPACR: full access to CP10 and CP11, the FPU, before any float instruction runs.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  asm volatile("dsb\n\tisb" ::: "memory");
#endif
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  bdd_semihost_exit(main());
}

// Vector table: initial stack pointer, reset, and every fault to one handler.
using handler = void (*)();
extern "C" __attribute__((section(".vectors"), used))
const handler bdd_vectors[16] = {reinterpret_cast<handler>(&__stack_top),
                                 reset_handler,
                                 fault_handler,
                                 fault_handler,
                                 fault_handler,
                                 fault_handler,
                                 fault_handler,
                                 nullptr,
                                 nullptr,
                                 nullptr,
                                 nullptr,
                                 fault_handler,
                                 fault_handler,
                                 nullptr,
                                 fault_handler,
                                 fault_handler};
