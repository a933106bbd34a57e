/* SPDX-License-Identifier: MIT */
/* Sections shared by the boards: vectors first, code and constants in flash, .data copied to RAM
   by the startup code, .bss zeroed, the stack below a retained region at the top of RAM. */
ENTRY(reset_handler)
SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH
  .init_array :
  {
    __init_array_start = .;
    KEEP(*(.init_array .init_array.*))
    __init_array_end = .;
  } > FLASH
  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  /* The top 1 KiB of RAM is outside every section: neither QEMU's loader nor the startup writes it,
     so it keeps its contents across a reset (the firmware example keeps a snapshot there). */
  bdd_retained = ORIGIN(RAM) + LENGTH(RAM) - 1024;
  __stack_top = bdd_retained;
  /DISCARD/ : { *(.ARM.exidx*) *(.ARM.extab*) *(.eh_frame*) *(.comment) }
}
