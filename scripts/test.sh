#!/usr/bin/env bash
# The README's second command: installs what is missing, builds, and runs the
# whole test suite with CTest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh"
cd "${QPOLE_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j"$(nproc)"
