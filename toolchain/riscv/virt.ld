/* SPDX-License-Identifier: MIT */
/* QEMU virt (RV32): DRAM at 0x80000000. The first 4 MiB stand for flash (code, constants, the .data
   image), the next 4 MiB for RAM; QEMU loads the ELF's segments, the startup copies .data. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x80000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x80400000, LENGTH = 4M
}
ENTRY(reset_entry)
SECTIONS
{
  .text :
  {
    KEEP(*(.text.reset_entry))
    *(.text .text.*)
    *(.rodata .rodata.* .srodata .srodata.*)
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
    *(.data .data.* .sdata .sdata.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* .sbss .sbss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  /* The top 1 KiB of RAM is outside every section: neither QEMU's loader nor the startup writes it,
     so it keeps its contents across a reset (the firmware example keeps a snapshot there). */
  bdd_retained = ORIGIN(RAM) + LENGTH(RAM) - 1024;
  __stack_top = bdd_retained;
  /DISCARD/ : { *(.eh_frame*) *(.comment) }
}
