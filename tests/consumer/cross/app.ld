/* SPDX-License-Identifier: MIT */
/* The consumer's own memory map and entry point. */
ENTRY(app_reset)
MEMORY { FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 16K }
SECTIONS {
  .app_vectors : { KEEP(*(.app_vectors)) } > FLASH
  .text : { *(.text*) *(.rodata*) } > FLASH
  .bss (NOLOAD) : { *(.bss*) *(COMMON) } > RAM
  .data : { *(.data*) } > RAM AT > FLASH
  /DISCARD/ : { *(.ARM.exidx*) *(.ARM.extab*) }
}
