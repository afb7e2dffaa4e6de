#!/usr/bin/env sh
# Builds smc-runtime's f32 paths for the Cortex-M4F (thumbv7em-none-eabihf, single-precision FPU)
# and fails if the code calls a double-precision routine (__aeabi_d*, libm functions that compute
# in f64) or uses an f64 instruction, i.e. if any f32 function would fall into software floating
# point. The libm routines the f32 paths do call (sqrtf, fmodf) are disassembled and checked too.
# Needs: rustup target add thumbv7em-none-eabihf; llvm-objdump (optional, for the libm check).
set -eu
cd "$(dirname "$0")/embedded-probe"
cargo rustc --quiet --release --target thumbv7em-none-eabihf -- --emit asm
asm=$(ls -t target/thumbv7em-none-eabihf/release/deps/*.s | head -n 1)
bad='aeabi_d|aeabi_[fil]2d|aeabi_d2|fminf|fmaxf|fmaf|sinf|cosf|tanf|expf|expm1f|logf|powf|libm4math3(sin|cos|tan|exp|log|pow)'
calls=$(grep -E '^\s+b(l)?(gt|lt|eq|ne|ge|le|hi|lo|vs)?(\.w)?\s' "$asm" | awk '{print $2}' | grep -v '^\.L' | sort | uniq -c)
echo "calls made by the f32 paths:"
echo "$calls"
status=0
if echo "$calls" | grep -E "$bad"; then status=1; fi
if grep -nE '\.f64' "$asm"; then status=1; fi
if command -v llvm-objdump >/dev/null; then
    lib=target/thumbv7em-none-eabihf/release/libsmc_runtime_embedded_probe.a
    for sym in $(echo "$calls" | awk '{print $2}' | grep -E 'libm'); do
        callee=$(llvm-objdump -d --disassemble-symbols="$sym" "$lib" 2>/dev/null |
            grep -E '\sbl?(\.w)?\s' | grep -oE '<[^>]+>' | grep -v "$sym" | sort -u || true)
        echo "$sym calls: ${callee:-nothing}"
        if echo "$callee" | grep -E "$bad"; then status=1; fi
        if llvm-objdump -d --disassemble-symbols="$sym" "$lib" 2>/dev/null | grep -E 'f64'; then status=1; fi
    done
fi
if [ "$status" -ne 0 ]; then
    echo "FAIL: double precision or an f64-internal libm call in f32 code" >&2
    exit 1
fi
echo "OK: no f64 arithmetic, no __aeabi_d*, no f64-internal libm calls"
