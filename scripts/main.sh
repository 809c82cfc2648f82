#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs
# qpole's main job.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh"
cd "$root"
exec ./build/src/cli/qpole train configs/seed/tabular.toml --out "runs/tabular-report-$(date +%Y%m%d-%H%M%S)" "$@"
