/*
 * startup.c -- reset and semihosting for the emulated Cortex-M4 of the
 * embedded checks (mps2_an386.ld): the vector table, .data and .bss set
 * up, the FPU turned on, main(), and the exit status handed to QEMU.
 */
#include <stdint.h>

#include "m4_support.h"

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__, __stack_top;
int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

/* ARM semihosting: bkpt 0xAB with the operation in r0, its argument in r1. */
static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void m4_exit(int ok)
{
    /* SYS_EXIT (0x18) with ADP_Stopped_ApplicationExit: QEMU exits 0; any
     * other reason (RunTimeErrorUnknown) makes it exit 1. */
    semihost(0x18, (const void *)(uintptr_t)(ok ? 0x20026 : 0x20023));
    for (;;) {
    }
}

void Fault_Handler(void)
{
    semihost(0x04, "m4: FAULT (hard fault, bus fault or usage fault)\n");
    m4_exit(0);
}

void Reset_Handler(void)
{
    uint32_t *src = &__etext, *dst = &__data_start__;
    while (dst < &__data_end__)
        *dst++ = *src++;
    for (dst = &__bss_start__; dst < &__bss_end__;)
        *dst++ = 0;
    /* CPACR: full access to CP10 and CP11, the FPU. */
    *(volatile uint32_t *)0xE000ED88 |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb");
    m4_exit(main() == 0);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, /* initial SP */
    Reset_Handler, Fault_Handler,            /* reset, NMI */
    Fault_Handler, Fault_Handler,            /* hard fault, memory management */
    Fault_Handler, Fault_Handler,            /* bus fault, usage fault */
};
