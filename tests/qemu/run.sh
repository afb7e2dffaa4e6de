#!/usr/bin/env bash
# Runs the generated f32 controllers on QEMU's mps2-an386 board (Cortex-M4F) and on the host:
#  1. every output of 2000 samples must equal the host's to f32 precision (reported: how many are
#     bit-identical, the largest difference in ulp);
#  2. the TCG plugin counts the instructions each step() executes (reported per controller).
# Needs Debian's qemu-system-arm (installed here when missing and apt-get can) and gcc.
set -euo pipefail
cd "$(dirname "$0")"
TARGET=thumbv7em-none-eabihf
# the CI shares one target directory between this crate and tests/embedded (same dependencies)
TDIR="${CARGO_TARGET_DIR:-target}"
OUT=$TDIR/qemu-run
mkdir -p "$OUT"

if ! command -v qemu-system-arm >/dev/null; then
  echo "-- installing qemu-system-arm (Debian)"
  install() { DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends qemu-system-arm >>"$OUT/apt.log" 2>&1; }
  # a fresh machine may have no package lists yet: refresh them once if the first try fails
  if ! install && ! (apt-get update -q >>"$OUT/apt.log" 2>&1 && install); then
    tail -5 "$OUT/apt.log" || true
    echo "SKIPPED: qemu-system-arm is not installed and could not be installed; the QEMU run did not happen"
    exit 0
  fi
fi
qemu-system-arm --version | head -1

echo "-- build: firmware ($TARGET), host side, plugin"
cargo build --release --target "$TARGET" --bin firmware
cargo build --release --bin host
gcc -shared -fPIC -O2 -Wall -Wextra -Werror -o "$OUT/libinsn_count.so" plugin/insn_count.c

echo "-- run on mps2-an386"
# marker words: see MARK_* in src/bin/firmware.rs and link.x
timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
  -chardev file,id=semi,path="$OUT/qemu.out" \
  -semihosting-config enable=on,target=native,chardev=semi \
  -kernel "$TDIR/$TARGET/release/firmware" \
  -plugin "$OUT/libinsn_count.so,begin=0x20000000,end=0x20000004,group=0x20000008" \
  -d plugin -D "$OUT/plugin.log"

echo "-- compare with the host, instructions per step"
"$TDIR/release/host" compare "$OUT/qemu.out" "$OUT/plugin.log"
