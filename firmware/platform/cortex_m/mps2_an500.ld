/* Linker script: Cortex-M7 on the QEMU mps2-an500 board model (Arm AN500 FPGA image).
 *
 * Memory map (QEMU hw/arm/mps2.c, checked with `info mtree` on qemu-system-arm 7.2):
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MiB   -> "FLASH": vector table, code, constants,
 *                                                    the load image of .data
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2/3, 4 MiB -> "RAM": .data, .bss, the stack
 * SSRAM1 is RAM in the model, but the image treats it as flash (nothing writes it), so the
 * layout is that of a real flash part: .data is copied from its load address by the reset
 * handler. The budgets of the product (flash <= 256 KiB, RAM <= 64 KiB) are checked by the
 * size report, not here, so that the self-test image (float and double, tests) still links.
 *
 * No heap: there is no heap region, no end/_end/__heap_* symbol for _sbrk, and the link fails
 * if an allocator was pulled in (ASSERTs at the end; fmp_check_no_heap.cmake re-checks the
 * final ELF with nm).
 */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Fixed-size main stack; override with -Wl,--defsym=__stack_size__=... */
__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 0x4000;

SECTIONS
{
  .isr_vector ORIGIN(FLASH) :
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    KEEP(*(.init)) KEEP(*(.fini))
  } > FLASH

  .rodata :
  {
    . = ALIGN(8);
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(8);
  } > FLASH

  /* Unwind tables: still emitted by libgcc even with -fno-exceptions (unused). */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array :
  {
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
  } > FLASH
  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  /* Static destructors never run on bare metal (the image exits through semihosting). */
  /DISCARD/ : { *(.fini_array*) *(.dtors*) }

  .data : ALIGN(8)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  /* The stack, right after the static data: static RAM + stack is one contiguous block,
     painted at reset for the high-water mark (fmp/cortex_m/stack.hpp). */
  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit__ = .;
    . = . + __stack_size__;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM

  __flash_used__ = LOADADDR(.data) + SIZEOF(.data) - ORIGIN(FLASH);
  __ram_used__ = __stack_top__ - ORIGIN(RAM);

  /* Debug sections. */
  .comment 0 : { *(.comment) }
  .ARM.attributes 0 : { KEEP(*(.ARM.attributes)) }
}

/* ---- No heap. An allocator is linked only if something references it, so its presence
   in the link is the error. (operator new/delete: Itanium-mangled names for ILP32.) ---- */
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r), "fmp no-heap: malloc is linked (a heap allocation was referenced)")
ASSERT(!DEFINED(free) && !DEFINED(_free_r), "fmp no-heap: free is linked (a heap allocation was referenced)")
ASSERT(!DEFINED(calloc) && !DEFINED(_calloc_r), "fmp no-heap: calloc is linked (a heap allocation was referenced)")
ASSERT(!DEFINED(realloc) && !DEFINED(_realloc_r), "fmp no-heap: realloc is linked (a heap allocation was referenced)")
ASSERT(!DEFINED(memalign) && !DEFINED(_memalign_r) && !DEFINED(aligned_alloc) && !DEFINED(posix_memalign), "fmp no-heap: an aligned allocator is linked")
ASSERT(!DEFINED(_sbrk) && !DEFINED(_sbrk_r) && !DEFINED(sbrk), "fmp no-heap: sbrk is linked")
ASSERT(!DEFINED(_Znwj) && !DEFINED(_Znaj) && !DEFINED(_ZnwjRKSt9nothrow_t) && !DEFINED(_ZnajRKSt9nothrow_t), "fmp no-heap: operator new is linked")
ASSERT(!DEFINED(_ZnwjSt11align_val_t) && !DEFINED(_ZnajSt11align_val_t), "fmp no-heap: aligned operator new is linked")
ASSERT(!DEFINED(_ZdlPv) && !DEFINED(_ZdaPv) && !DEFINED(_ZdlPvj) && !DEFINED(_ZdaPvj), "fmp no-heap: operator delete is linked")
ASSERT(!DEFINED(_ZdlPvSt11align_val_t) && !DEFINED(_ZdaPvSt11align_val_t), "fmp no-heap: aligned operator delete is linked")
