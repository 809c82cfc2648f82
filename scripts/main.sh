#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs
# qpole's main job: every experiment of the seed report, with seeds chosen by
# the data (--decide; Rainbow's ablation at fixed 10 seeds),
# then the HTML report (runs/reproduce/report.html). Running it again skips
# the runs that have finished. Extra arguments go to `qpole reproduce`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh"
cd "$root"
exec ./build/src/cli/qpole reproduce --decide --out runs/reproduce "$@"
