/* The test runner's start on a bare Cortex-M4F: the vector table, the reset handler (zero .bss,
 * the FPU on, unaligned accesses and divisions by zero made faults so that the code is held to
 * the target's rules), main, and its result to QEMU by semihosting. A fault ends the run naming
 * it. */
#include <stdint.h>
#include <stdio.h>

int main(void);
void reset_handler(void);
void initialise_monitor_handles(void); /* newlib's semihosting (librdimon) */

extern uint32_t __bss_start__, __bss_end__, __stack_top;

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CCR (*(volatile uint32_t *)0xE000ED14u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define CCR_UNALIGN_TRP (1u << 3)
#define CCR_DIV_0_TRP (1u << 4)

/* SYS_EXIT_EXTENDED: the application ended with `code` (QEMU exits with it). */
static void semihosting_exit(int code) {
  uint32_t block[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, (uint32_t)code};
  register uint32_t operation __asm__("r0") = 0x20u;
  register uint32_t *parameter __asm__("r1") = block;
  __asm__ volatile("bkpt 0xab" : : "r"(operation), "r"(parameter) : "memory");
  for (;;) {
  }
}

static void fault_handler(void) {
  static const char hex[] = "0123456789abcdef";
  char status[11] = "0x";
  for (int i = 0; i < 8; ++i) status[2 + i] = hex[(SCB_CFSR >> (28 - 4 * i)) & 0xFu];
  status[10] = '\0';
  (void)fputs("FAULT: configurable fault status ", stdout);
  (void)fputs(status, stdout);
  (void)fputs(" (bit 24: an unaligned access, 25: a division by zero, 0-15: a bad address)\n", stdout);
  (void)fflush(stdout);
  semihosting_exit(3);
}

void reset_handler(void) {
  for (uint32_t *p = &__bss_start__; p < &__bss_end__; ++p) *p = 0u;
  SCB_CPACR |= 0xFu << 20; /* CP10 and CP11: the FPU */
  __asm__ volatile("dsb\n isb" ::: "memory");
  SCB_CCR |= CCR_UNALIGN_TRP | CCR_DIV_0_TRP;
  initialise_monitor_handles();
  const int result = main();
  (void)fflush(stdout);
  semihosting_exit(result);
}

typedef void (*vector)(void);
__attribute__((section(".vectors"), used)) static const vector vectors[16] = {
    (vector)(uintptr_t)&__stack_top, reset_handler, fault_handler, fault_handler, fault_handler, fault_handler,
    fault_handler, 0, 0, 0, 0, fault_handler, fault_handler, 0, fault_handler, fault_handler,
};
