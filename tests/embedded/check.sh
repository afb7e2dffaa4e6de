#!/usr/bin/env bash
# Embedded checks for the generated f32 controllers (chapters 3, 4, 5, 6, 7, 9) on thumbv7em-none-eabihf
# (Cortex-M4F):
#  1. the no_std consumer links: the panic handler references an undefined symbol, so a surviving
#     panic path in any step() is a link error (rust-lld: undefined symbol __smc_step_has_a_panic_path);
#  2. no software double-precision routine is linked (the M4F FPU is single precision only, so f64
#     arithmetic would become __aeabi_d* / *df* calls);
#  3. flash/RAM readout: ELF section sizes, flash per step() (the `smc_*_step` entry points: with
#     LTO each step body is inlined into its entry), and the shared routines they call.
set -euo pipefail
cd "$(dirname "$0")"
TARGET=thumbv7em-none-eabihf
# the CI shares one target directory between this crate and tests/qemu (same dependencies)
TDIR="${CARGO_TARGET_DIR:-target}"
ELF=$TDIR/$TARGET/release/smc-embedded-check

echo "-- build (link = no-panic check)"
cargo build --release --target "$TARGET"

# Symbol tool: the toolchain's llvm-nm/llvm-size (rustup component llvm-tools) if present, else
# binutils, else fall back to the assembly the compiler emits.
rustup component add llvm-tools >/dev/null 2>&1 || true
BIN="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"
NM=""; SIZE=""
# SMC_CHECK_ASM=1 forces the assembly fallback (to test it).
if [ "${SMC_CHECK_ASM:-0}" != 1 ]; then
if [ -x "$BIN/llvm-nm" ]; then NM="$BIN/llvm-nm"; SIZE="$BIN/llvm-size"
elif command -v nm >/dev/null && command -v size >/dev/null; then NM=nm; SIZE=size; fi
fi

# Software double routines (AEABI names and libgcc/compiler-rt names).
DOUBLE_RE='__aeabi_(d[a-z0-9]+|[a-z0-9]*2d)\b|__(add|sub|mul|div|neg)df3|__(extendsfdf2|truncdfsf2)|__(eq|ne|lt|le|gt|ge|un|cmp)df2|__fix(uns)?df|__float(un)?[sd]idf'

echo "-- double-precision soft-float routines in the image"
if [ -n "$NM" ]; then
  syms="$("$NM" "$ELF")"
else
  echo "(no nm: grepping the emitted assembly)"
  cargo rustc --release --target "$TARGET" -- --emit=asm >/dev/null
  syms="$(cat $TDIR/$TARGET/release/deps/smc_embedded_check-*.s)"
fi
if grep -Eq "$DOUBLE_RE" <<<"$syms"; then
  echo "FAIL: f32 controllers call software double routines:"
  grep -Eo "$DOUBLE_RE" <<<"$syms" | sort -u
  exit 1
fi
echo "none"

if [ -n "$NM" ]; then
  echo "-- sections (flash = .text + .rodata + .data, RAM = .data + .bss)"
  "$SIZE" -A "$ELF"
  echo "-- code size per symbol (bytes; identical step bodies are folded to one address)"
  "$NM" -S --size-sort "$ELF" | while read -r _addr size _kind name; do
    printf '%6d  %s\n' "$((16#$size))" "$name"
  done
  echo "-- flash per step() (bytes of code in the entry point; shared routines listed below, once)"
  table="$("$NM" -S --size-sort "$ELF")"
  steps=0; total=0
  while read -r _addr size _kind name; do
    case "$name" in
      smc_*_step) printf '%6d  %s\n' "$((16#$size))" "${name%_step}"; steps=$((steps + 16#$size)) ;;
      smc_entry) ;;
      *) shared_list+="$(printf '%6d  %s' "$((16#$size))" "$name")"$'\n'; total=$((total + 16#$size)) ;;
    esac
  done <<<"$table"
  printf '%6d  all step() entry points\n' "$steps"
  echo "-- shared routines (called by the steps that need them; counted once)"
  printf '%s' "${shared_list:-}"
  printf '%6d  shared total\n' "$total"
fi
