#!/usr/bin/env bash
# Each preset in configs/tuned/ is what 'qpole tune configs/tune/NAME.toml'
# makes (issue 17: presets made by the tuner, with their held-out result in
# the header): the tuning is run from the source directory, as the preset's
# header says, and its best.toml must equal the shipped preset byte for byte.
# Usage: tuned_preset_test.sh QPOLE_BINARY SOURCE_DIR [NAME...]
# With no NAME, all six presets. Release-build cost with --jobs 2 on the
# idle 2-core machine, 25 December 2026 (docs/tuning.md): tabular 16 s, dqn
# 4 min 47 s, ddqn 3 min 57 s, dueling 5 min 07 s, c51 6 min 23 s, rainbow
# longer (docs/tuning.md). ctest runs tabular and dqn; the sanitizer stages
# skip both, since the code they run is run under ASan by tune_test and
# tune_cli_test.
set -u
source "$(dirname "$0")/lib.sh" "$@"
shift 2
names=("$@")
((${#names[@]})) || names=(tabular dqn ddqn dueling c51 rainbow)

for name in "${names[@]}"; do
  preset="$src/configs/tuned/$name.toml"
  (cd "$src" && "$qpole" tune "configs/tune/$name.toml" --out "$work/$name" --jobs 2 -q) \
    >"$work/out" 2>"$work/err" && ok || { bad "tune configs/tune/$name.toml"; cat "$work/err"; }
  if cmp -s "$work/$name/best.toml" "$preset"; then
    ok
  else
    bad "configs/tuned/$name.toml is not the tuning's best.toml:"
    diff "$work/$name/best.toml" "$preset" | head -20
  fi
  # The held-out result (the mean, under solve_rate after its rate), the
  # seeds each network solved, and which config the preset holds.
  grep -qE "^#   this config: (solve_rate [0-9.]+, [0-9]+ of [0-9]+ seeds with .*, )?mean " "$preset" \
    && ok || bad "$name: no held-out line"
  grep -q "^#   solved on the held-out seeds (>= 475), final / kept network: this config " "$preset" \
    && ok || bad "$name: no held-out solve counts"
  grep -q "^# Preset: " "$preset" && ok || bad "$name: no preset line"
  # Every shipped space has base_trial = true; the summary names it apart
  # from the count of drawn trials.
  grep -q "^tune $name: 64 trials and the base config, best " "$work/out" && ok \
    || bad "$name: summary line: $(head -1 "$work/out")"
  grep -q "^# Made by 'qpole tune configs/tune/$name.toml'" "$preset" && ok \
    || bad "$name: the header does not name its space file"
done
finish tuned_preset_test
