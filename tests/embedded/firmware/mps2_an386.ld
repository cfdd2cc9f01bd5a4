/* Memory map of QEMU's mps2-an386 (ARM's AN386 FPGA image, Cortex-M4):
 * 4 MB of SSRAM at 0 taken as flash (code, constants, the vector table),
 * 4 MB at 0x20000000 as RAM.  The stack is the top STACK_SIZE bytes of
 * RAM, below it the heap newlib's printf asks for (the harness's, never
 * the library's: lib/ allocates nothing). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
STACK_SIZE = 0x40000;
ENTRY(Reset_Handler)
SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        KEEP(*(.init)) KEEP(*(.fini))
        . = ALIGN(4);
    } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
    __etext = .;
    .data : AT(__etext) {
        __data_start__ = .;
        *(.data*)
        . = ALIGN(4);
        __data_end__ = .;
    } > RAM
    .bss (NOLOAD) : {
        __bss_start__ = .;
        *(.bss*) *(COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > RAM
    end = .;
    __end__ = .;
    __stack_limit = ORIGIN(RAM) + LENGTH(RAM) - STACK_SIZE;
    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
    __HeapLimit = __stack_limit;
}
