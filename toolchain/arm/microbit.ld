/* SPDX-License-Identifier: MIT */
/* QEMU microbit (nRF51, Cortex-M0): 256 KiB flash at 0, 16 KiB RAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
INCLUDE arm-sections.ld
