#!/usr/bin/env bash
# Cross-builds the qpole CLI for aarch64 Linux with Debian's cross compiler
# (cmake/aarch64-linux-gnu.cmake) into build-aarch64/ (or $QPOLE_CROSS_DIR),
# and writes build-aarch64/qpole-qemu, which runs it under qemu-user.
# Tests, benchmarks and the Python module are left out (they would need
# the target's GoogleTest, Google Benchmark and Python). Installs the cross
# compiler and qemu-user when missing (Debian packages, as root).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${QPOLE_CROSS_DIR:-$root/build-aarch64}"
missing=()
command -v aarch64-linux-gnu-g++ > /dev/null || missing+=(g++-aarch64-linux-gnu)
command -v qemu-aarch64 > /dev/null || missing+=(qemu-user)
if [ "${#missing[@]}" -gt 0 ]; then
  echo "cross_aarch64: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" > /dev/null
fi
source "$root/scripts/ccache.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$root/cmake/aarch64-linux-gnu.cmake" "${launcher[@]}" > /dev/null
cmake --build "$build" -j"$(nproc)" --target qpole
cat > "$build/qpole-qemu" <<'WRAP'
#!/bin/sh
exec qemu-aarch64 -L /usr/aarch64-linux-gnu "$(dirname "$0")/src/cli/qpole" "$@"
WRAP
chmod +x "$build/qpole-qemu"
echo "cross_aarch64: $build/qpole-qemu"
