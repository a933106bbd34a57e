/* SPDX-License-Identifier: MIT */
/* QEMU mps2-an386 (Cortex-M4): 4 MiB code memory at 0, 4 MiB SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE arm-sections.ld
