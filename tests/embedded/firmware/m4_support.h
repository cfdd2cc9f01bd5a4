/*
 * m4_support.h -- what the emulated checks need of the bare Cortex-M4
 * (startup.c, check.c): exit through semihosting, the stack pointer and
 * stack painting, and an instruction counter.
 */
#ifndef OPTRI_M4_SUPPORT_H
#define OPTRI_M4_SUPPORT_H

#include <stdint.h>

/* Ends the emulation: QEMU exits 0 when ok, else 1. */
void m4_exit(int ok) __attribute__((noreturn));

static inline uintptr_t m4_sp(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

#endif
