/* SPDX-License-Identifier: MIT */
/* The instruction clock of the M4F benchmark programs (m4f-bench.c,
 * m4f-corner-photo.c): SysTick on the processor clock, its 24-bit wraps
 * counted by its interrupt; under QEMU's -icount shift=6 an instruction
 * is 1.6 ticks (m4f-bench.c says why). Include once per program. */
#ifndef CCAL_M4F_CLOCK_H
#define CCAL_M4F_CLOCK_H

#include <stdint.h>

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u) /* bit 26: SysTick pending */

static volatile uint32_t wraps_; /* SysTick's wraps, counted by its interrupt */

void arm_systick_isr(void); /* picolibc's vector table entry (weak there) */
void arm_systick_isr(void)
{
    wraps_++;
}

/* SysTick running from 0xFFFFFF on the processor clock, its interrupt on */
static void clock_start_(void)
{
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 7u;
}

/* the clock in ticks: the wraps and the down-counter read consistently */
static uint64_t ticks_(void)
{
    uint32_t w, c, pend;
    do {
        w = wraps_;
        c = SYST_CVR;
        pend = (SCB_ICSR >> 26) & 1u;
    } while (w != wraps_);
    if (pend && c > 0x800000u) {
        w++; /* read after the reload, before the interrupt counted it */
    }
    return ((uint64_t)w << 24) + (uint64_t)(0xFFFFFFu - c);
}

/* instructions between two clock readings */
static long instr_(uint64_t a, uint64_t b)
{
    return (long)(((b - a) * 5u + 4u) / 8u); /* ticks / 1.6 */
}

#endif /* CCAL_M4F_CLOCK_H */
