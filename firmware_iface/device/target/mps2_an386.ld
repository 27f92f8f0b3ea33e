/* The MPS2 AN386 (Cortex-M4) as QEMU models it: 4 MiB of SSRAM at 0 (code; the vector table at its
 * start) and 4 MiB at 0x20000000 (data, the heap newlib's printf takes, the stack). QEMU loads each
 * section where it is linked, so nothing is copied at reset. */
MEMORY
{
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rw) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(reset_handler)

SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
  } > CODE

  .ARM.exidx : { *(.ARM.exidx*) } > CODE

  .data : { *(.data*) . = ALIGN(4); } > DATA

  .bss (NOLOAD) : {
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > DATA

  /* newlib's sbrk grows the heap from `end`; the stack comes down from the top. */
  end = .;
  __stack_top = ORIGIN(DATA) + LENGTH(DATA);
}
