/* mps2-an386 (Cortex-M4F): 4 MiB ZBT SSRAM1 at 0 (code, vector table at reset), 4 MiB SSRAM2/3 at
   0x2000_0000 (the first 16 bytes are the marker words the instruction-count plugin watches; the
   stack grows down from the top). */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000010, LENGTH = 4M - 16
}

ENTRY(smc_reset);

SECTIONS
{
  .vector_table ORIGIN(FLASH) :
  {
    LONG(ORIGIN(RAM) + LENGTH(RAM));
    KEEP(*(.vector_table.exceptions));
  } > FLASH

  .text : { *(.text .text.*); } > FLASH
  .rodata : ALIGN(4) { *(.rodata .rodata.*); } > FLASH
  .data : ALIGN(4) { *(.data .data.*); } > RAM
  .bss (NOLOAD) : ALIGN(4) { *(.bss .bss.*); *(COMMON); } > RAM

  /DISCARD/ : { *(.ARM.exidx .ARM.exidx.* .ARM.extab.*); }
}
