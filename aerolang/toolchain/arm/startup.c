/*
 * startup.c - reset and fault handling for the bare-metal test harness (Cortex-M3/M4F).
 *
 * Reset_Handler copies .data from flash, zeroes .bss, enables the FPU when the build uses
 * one, runs main() and passes its return value to the emulator as the exit status. Every
 * fault or unexpected exception prints a line and exits with a fixed code, so a run under
 * QEMU always ends (the Python side adds a timeout for guest code that spins).
 */
#include <stdint.h>

#include "semihost.h"

#define EXIT_FAULT 250
#define EXIT_UNEXPECTED_IRQ 251

/* symbols of cm.ld; declared as arrays so they are only indexed, never compared */
/* cppcheck-suppress misra-c2012-8.11 ; DEV-H001 linker symbols have no C size */
extern uint32_t __data_load__[];
/* cppcheck-suppress misra-c2012-8.11 ; DEV-H001 linker symbols have no C size */
extern uint32_t __data_start__[];
/* cppcheck-suppress misra-c2012-8.11 ; DEV-H001 linker symbols have no C size */
extern uint32_t __data_end__[];
/* cppcheck-suppress misra-c2012-8.11 ; DEV-H001 linker symbols have no C size */
extern uint32_t __bss_start__[];
/* cppcheck-suppress misra-c2012-8.11 ; DEV-H001 linker symbols have no C size */
extern uint32_t __bss_end__[];
/* cppcheck-suppress misra-c2012-8.11 ; DEV-H001 linker symbols have no C size */
extern uint32_t __stack_top__[];

extern int main(void);

void Reset_Handler(void);
void Fault_Handler(void);
void Default_Handler(void);

/* The first entry is the initial stack pointer, a data pointer: ISO C forbids storing it
   in a function-pointer array, hence the struct. */
typedef struct {
    uint32_t *initial_sp;
    void (*handlers[15])(void);
} vector_table_t;

extern const vector_table_t aero_vector_table;
__attribute__((section(".isr_vector"), used)) const vector_table_t aero_vector_table = {
    __stack_top__,
    {
        Reset_Handler,   /* Reset */
        Fault_Handler,   /* NMI */
        Fault_Handler,   /* HardFault */
        Fault_Handler,   /* MemManage */
        Fault_Handler,   /* BusFault */
        Fault_Handler,   /* UsageFault */
        0, 0, 0, 0,      /* reserved */
        Default_Handler, /* SVCall */
        Default_Handler, /* DebugMonitor */
        0,               /* reserved */
        Default_Handler, /* PendSV */
        Default_Handler, /* SysTick */
    },
};

static uint32_t word_count(const uint32_t *begin, const uint32_t *end)
{
    /* cppcheck-suppress misra-c2012-11.4 ; DEV-H002 distance between linker symbols */
    return (uint32_t)(((uintptr_t)end - (uintptr_t)begin) / sizeof(uint32_t));
}

void Reset_Handler(void)
{
    const uint32_t data_words = word_count(__data_start__, __data_end__);
    const uint32_t bss_words = word_count(__bss_start__, __bss_end__);
    uint32_t i;
    for (i = 0U; i < data_words; i++) {
        __data_start__[i] = __data_load__[i];
    }
    for (i = 0U; i < bss_words; i++) {
        __bss_start__[i] = 0U;
    }
#if defined(__ARM_FP)
    {
        /* CPACR: full access to coprocessors 10 and 11 (the FPU), else the first VFP
           instruction raises a UsageFault */
        /* cppcheck-suppress misra-c2012-11.4 ; DEV-H002 memory-mapped register */
        volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88UL;
        *cpacr |= (uint32_t)0xFU << 20U;
        __asm__ volatile("dsb\n\tisb" ::: "memory");
    }
#endif
    semihost_exit((int32_t)main());
}

void Fault_Handler(void)
{
    semihost_write("FAULT\n");
    semihost_exit(EXIT_FAULT);
}

void Default_Handler(void)
{
    semihost_write("UNEXPECTED EXCEPTION\n");
    semihost_exit(EXIT_UNEXPECTED_IRQ);
}
