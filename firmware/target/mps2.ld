/* Memory map of the QEMU MPS2 boards mps2-an500 (Cortex-M7) and mps2-an386 (Cortex-M4F):
 * code SSRAM at 0x00000000 (4 MiB; QEMU's -kernel loads the ELF here), data SSRAM at
 * 0x20000000 (4 MiB). Layout of the data RAM, from its base upwards:
 *
 *   0x20000000  stack (grows down towards the RAM base: an overflow runs into unmapped
 *               memory and faults instead of silently overwriting .data/.bss)
 *               .data, .bss
 *   end         no heap: the heap has size 0 and _sbrk traps (see heap_trap.cpp)
 *
 * .data has its load address in code memory (as it would in flash on hardware) and the
 * startup copies it; on these boards code memory is RAM, so the copy is just a few stores.
 */
ENTRY(Reset_Handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Stack size: override with -Wl,--defsym=__stack_size=... */
__stack_size = DEFINED(__stack_size) ? __stack_size : 0x10000;
/* Separate small stack for the fault handler, so a stack overflow can still be reported. */
__fault_stack_size = 0x400;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > CODE

  /* Unwind tables: present in libgcc/libstdc++ objects even though our code has none. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > CODE
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > CODE
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > CODE

  .stack (NOLOAD) :
  {
    . = ALIGN(32);  /* the MPU guard region (stack_guard.h) is the lowest 32 bytes */
    __stack_bottom = .;
    . = . + __stack_size;
    . = ALIGN(8);
    __stack_top = .;
    __fault_stack_bottom = .;
    . = . + __fault_stack_size;
    . = ALIGN(8);
    __fault_stack_top = .;
  } > RAM

  .data :
  {
    . = ALIGN(8);
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > CODE
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  /* newlib expects these; the heap is empty (size 0) and _sbrk traps. */
  end = __bss_end__;
  __end__ = __bss_end__;
  __heap_start = __bss_end__;
  __heap_limit = __bss_end__;
  __ram_end = ORIGIN(RAM) + LENGTH(RAM);

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
