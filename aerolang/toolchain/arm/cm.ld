/*
 * cm.ld - memory map for the AeroLang bare-metal test harness on QEMU's MPS2 boards
 * (mps2-an386 Cortex-M4F, mps2-an385 Cortex-M3; also lm3s6965evb and mps2-an500).
 * The vector table sits at address 0, where the core fetches its initial SP and PC.
 */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

__stack_size__ = 0x2000;

SECTIONS
{
    .isr_vector : ALIGN(4)
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        KEEP(*(.init))
        KEEP(*(.fini))
        . = ALIGN(4);
    } > FLASH

    /* libgcc's unwinding tables for the soft-float helpers */
    .ARM.exidx : ALIGN(4)
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH

    .data : ALIGN(4)
    {
        __data_start__ = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end__ = .;
    } > RAM AT > FLASH
    __data_load__ = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start__ = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > RAM

    /* no heap: the runtime and the generated code allocate statically */
    end = .;
    __end__ = .;

    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_limit__ = .;
        . = . + __stack_size__;
        __stack_top__ = .;
    } > RAM

    ASSERT(__stack_top__ <= ORIGIN(RAM) + LENGTH(RAM), "RAM overflow: .data + .bss + stack")
}
