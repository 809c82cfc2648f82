#!/usr/bin/env bash
# The same bytes whatever the CPU (issue 10). Runs a fixed set of short runs
# (the seed DQN and Double DQN presets, both tuned presets, the PER + n-step
# preset, a tabular run and a short study) once per NN kernel this CPU can
# run (QPOLE_KERNEL=avx512, avx2, generic), then
#   1. requires every kernel's output files to be byte-identical, and
#   2. compares their SHA-256 (every file except timing.json) with the table
#      recorded in tests/data/run_checksums.txt, so that a machine of another
#      CPU class checks against the bytes the development machine produced.
# Figures are off (output.figures = false): they are gnuplot's bytes, not
# qpole's.
#
# Usage: checksums.sh QPOLE SOURCE_DIR [--record]
#   --record rewrites tests/data/run_checksums.txt from this machine's runs
#   (after an intended change of results; say so in the commit).
set -euo pipefail
q=$(realpath "$1")
src=$2
mode=${3:-check}
# Configs are named relative to the source root: study.json records the study
# file's path as given, and the bytes must not depend on where the checkout is.
cd "$src"
table=tests/data/run_checksums.txt
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

short_eval=(--set eval.episodes=10 --set output.figures=false)
# name | config | extra --set arguments
runs=(
  "seed_dqn|configs/seed/dqn.toml|--set dqn.episodes=40"
  "seed_ddqn|configs/seed/ddqn.toml|--set dqn.episodes=40"
  "tuned_dqn|configs/tuned/dqn.toml|--set dqn.total_steps=1500"
  "tuned_ddqn|configs/tuned/ddqn.toml|--set dqn.total_steps=1500"
  "per_nstep|configs/tuned/ddqn.toml|--set dqn.replay=prioritized --set dqn.n_step=3 --set dqn.total_steps=1500"
  "tabular|configs/seed/tabular.toml|--set tabular.episodes=300"
  "rainbow|configs/tuned/rainbow.toml|--set dqn.total_steps=800 --set dqn.learning_starts=400 --set dqn.eval_every=400"
)

manifest() {  # DIR -> "sha256  relative/path" lines, sorted, timing.json excluded
  (cd "$1" && find . -type f ! -name timing.json -print0 | LC_ALL=C sort -z |
     xargs -0 sha256sum | sed 's|  \./|  |')
}

kernels=()
for k in avx512 avx2 generic; do
  out=$work/$k
  mkdir -p "$out"
  if ! QPOLE_KERNEL=$k "$q" train configs/seed/dqn.toml --set dqn.episodes=1 \
        --set eval.episodes=0 --set output.figures=false --out "$work/probe-$k" -q \
        2> "$work/probe-$k.err" > /dev/null; then
    if grep -q "cannot run that kernel" "$work/probe-$k.err"; then
      echo "checksums: kernel $k: not supported by this CPU, skipped"
      continue
    fi
    cat "$work/probe-$k.err" >&2
    exit 1
  fi
  kernels+=("$k")
  for r in "${runs[@]}"; do
    IFS='|' read -r name config extra <<< "$r"
    # shellcheck disable=SC2086
    QPOLE_KERNEL=$k "$q" train "$config" $extra "${short_eval[@]}" \
      --out "$out/$name" -q > /dev/null
  done
  QPOLE_KERNEL=$k "$q" sweep configs/studies/dqn_vs_ddqn.toml --quick \
    --out "$out/study" --jobs 2 -q > /dev/null
  manifest "$out" > "$work/$k.sums"
  echo "checksums: kernel $k: $(wc -l < "$work/$k.sums") files"
done

first=${kernels[0]}
status=0
for k in "${kernels[@]:1}"; do
  if ! diff "$work/$first.sums" "$work/$k.sums" > "$work/diff"; then
    echo "checksums: FAIL: kernels $first and $k wrote different bytes:" >&2
    cat "$work/diff" >&2
    status=1
  fi
done
[ "$status" = 0 ] && echo "checksums: every kernel (${kernels[*]}) wrote the same bytes"

if [ "$mode" = "--record" ]; then
  tmp=$(mktemp "$table.XXXXXX")
  {
    echo "# SHA-256 of every file (timing.json excepted) of the runs in tests/checksums.sh,"
    echo "# recorded by: tests/checksums.sh build/src/cli/qpole . --record"
    echo "# on $(uname -m), kernels: ${kernels[*]}"
    cat "$work/$first.sums"
  } > "$tmp"
  mv "$tmp" "$table"
  echo "checksums: recorded $(wc -l < "$work/$first.sums") checksums in $table"
  exit "$status"
fi

if ! diff <(grep -v '^#' "$table") "$work/$first.sums" > "$work/diff"; then
  echo "checksums: FAIL: this machine's bytes differ from $table (recorded elsewhere):" >&2
  cat "$work/diff" >&2
  status=1
else
  echo "checksums: all $(wc -l < "$work/$first.sums") files match $table"
fi
exit "$status"
