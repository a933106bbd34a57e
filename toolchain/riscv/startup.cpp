// SPDX-License-Identifier: MIT
// Minimal bare-metal startup for QEMU's RV32 virt machine: an entry that sets the stack pointer, a
// reset handler that copies .data, zeroes .bss, installs a trap handler, runs static constructors and
// main(), and semihosting to print and to exit with main's status.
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

// The first instruction QEMU runs (the linker script puts it at the start of DRAM): no stack yet.
__attribute__((naked, section(".text.reset_entry"))) void reset_entry() {
  asm volatile(
      "la sp, __stack_top\n\t"
      "j reset_handler");
}
// Any trap (illegal instruction, misaligned or faulting access): report and exit 3.
__attribute__((naked, aligned(4))) void trap_entry() { asm volatile("j fault_handler"); }
}

namespace {
// RISC-V semihosting: a0 = operation, a1 = argument block; the uncompressed sequence
// slli x0, x0, 0x1f / ebreak / srai x0, x0, 7 traps into QEMU.
std::uintptr_t semihost(std::uintptr_t op, const void* arg) {
  register std::uintptr_t a0 asm("a0") = op;
  register const void* a1 asm("a1") = arg;
  asm volatile(
      ".option push\n\t"
      ".option norvc\n\t"
      ".balign 16\n\t"
      "slli x0, x0, 0x1f\n\t"
      "ebreak\n\t"
      "srai x0, x0, 7\n\t"
      ".option pop"
      : "+r"(a0)
      : "r"(a1)
      : "memory");
  return a0;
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

// A system reset through the virt machine's test device (0x100000, FINISHER_RESET): the hart restarts
// at the reset vector, RAM keeps its contents. Exits with 4 if the reset does not come.
extern "C" [[noreturn]] void bdd_board_reset() {
  *reinterpret_cast<volatile std::uint32_t*>(0x100000u) = 0x7777u;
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
  // (zicsr spelled out: -march=rv32imac_zicsr would leave GCC 12's rv32imac multilib for rv64's libgcc)
  asm volatile(".option push\n\t.option arch, +zicsr\n\tcsrw mtvec, %0\n\t.option pop" : : "r"(&trap_entry));
  volatile std::uint32_t* dst = &__data_start;
  const volatile std::uint32_t* src = &__data_load;
  while (dst < &__data_end) *dst++ = *src++;
  for (volatile std::uint32_t* p = &__bss_start; p < &__bss_end; ++p) *p = 0;
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  bdd_semihost_exit(main());
}
