/* Memory map of the ARM MPS2 FPGA boards as qemu models them: AN500
 * (Cortex-M7) and AN386 (Cortex-M4) alike. The image lives in SSRAM1 at 0x0,
 * the board's "flash" (the vector table is read from there at reset); data in
 * SSRAM2/3 at 0x20000000. 4 MiB each — far above this firmware's budget of
 * 256 KiB each, which the footprint test checks instead (check_footprint.cmake).
 *
 * The stack comes first in RAM, below .data and .bss: a stack overflow runs
 * off the bottom of RAM, below 0x20000000, and faults instead of silently
 * overwriting the engine. Tried with a 2 KiB stack: qemu stops with
 * "Lockup" and status 134 (the fault handler's own stacking fails too),
 * which run_firmware.cmake reports. Its size is FIRMWARE_STACK_SIZE (--defsym).
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

SECTIONS
{
  .vectors :
  {
    KEEP(*(.vectors))
  } > FLASH

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables: the code is built without exceptions, but libgcc's
   * objects may still carry index entries. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  /* Static constructors, run by __libc_init_array from the reset handler. */
  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = . + FIRMWARE_STACK_SIZE;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  /* No heap: nothing lies beyond .bss. newlib's _sbrk (never linked: see
   * heap_stub.cmake) would start here. */
  end = .;
  _end = .;
}
