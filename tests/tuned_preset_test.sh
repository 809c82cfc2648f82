#!/usr/bin/env bash
# configs/tuned/tabular.toml is what 'qpole tune configs/tune/tabular.toml'
# makes (issue 17: a preset made by the tuner, with its held-out result in
# its header): the tuning is run from the source directory, as the preset's
# header says, and its best.toml must equal the shipped preset byte for
# byte. About 30 CPU-s in a Release build, so the sanitizer stages skip it.
# Usage: tuned_preset_test.sh QPOLE_BINARY SOURCE_DIR
set -u
source "$(dirname "$0")/lib.sh" "$@"

(cd "$src" && "$qpole" tune configs/tune/tabular.toml --out "$work/tabular" --jobs 2 -q) \
  >"$work/out" 2>"$work/err" && ok || { bad "tune configs/tune/tabular.toml"; cat "$work/err"; }
if cmp -s "$work/tabular/best.toml" "$src/configs/tuned/tabular.toml"; then
  ok
else
  bad "configs/tuned/tabular.toml is not the tuning's best.toml:"
  diff "$work/tabular/best.toml" "$src/configs/tuned/tabular.toml" | head -20
fi
grep -q "^#   this config: mean " "$src/configs/tuned/tabular.toml" && ok || bad "no held-out line"
finish tuned_preset_test
