#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs
# qpole's main job: every experiment of the seed report with 10 seeds each,
# then the HTML report (runs/reproduce/report.html). Running it again skips
# the runs that have finished. Extra arguments go to `qpole reproduce`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh"
cd "$root"
exec ./build/src/cli/qpole reproduce --out runs/reproduce "$@"
