#!/usr/bin/env bash
# CI stage (issue 10): the same bytes on aarch64. Cross-builds qpole for
# aarch64 (scripts/cross_aarch64.sh), then under qemu-user
#   1. qpole verify-env against Gymnasium's recorded trajectories, and
#   2. tests/checksums.sh: every file of the checksum runs (generic kernel,
#      the only one on aarch64) against tests/data/run_checksums.txt, the
#      bytes recorded on x86-64.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${QPOLE_CROSS_DIR:-$root/build-aarch64}"
bash "$root/scripts/cross_aarch64.sh"
q="$build/qpole-qemu"
cd "$root"
"$q" verify-env tests/data/cartpole_golden_public.json
bash tests/checksums.sh "$q" "$root"
