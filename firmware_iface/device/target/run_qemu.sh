#!/usr/bin/env bash
# Runs a Cortex-M program on QEMU's MPS2 AN386 (Cortex-M4), its output by semihosting; exits with
# the program's code (SYS_EXIT_EXTENDED), or 124 when it has not ended within the bound.
# Usage: run_qemu.sh PROGRAM.elf [SECONDS (default 60)]
set -u
[ $# -ge 1 ] || { echo "usage: run_qemu.sh PROGRAM.elf [SECONDS]" >&2; exit 2; }
exec timeout "${2:-60}" qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -kernel "$1"
