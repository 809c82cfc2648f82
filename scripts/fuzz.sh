#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with Debian's clang 14 and
# AddressSanitizer + UndefinedBehaviorSanitizer, then runs each for a bounded
# time on a copy of its seed corpus.
#
#   bash scripts/fuzz.sh                  # every target, 60 s each
#   QPOLE_FUZZ_SECONDS=3600 bash scripts/fuzz.sh checkpoint   # one target, longer
#
# Build directory: $QPOLE_FUZZ_DIR (default build-fuzz/). A finding (crash,
# sanitizer report, exception other than qpole::Error, failed property,
# timeout of $QPOLE_FUZZ_TIMEOUT s on one input) is saved under
# build-fuzz/findings/<target>/ and fails the script; copy it into
# fuzz/regressions/<target>/ with the fix, and the normal test suite
# (fuzz_replay_<target>) runs it from then on.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${QPOLE_FUZZ_DIR:-$root/build-fuzz}"
seconds="${QPOLE_FUZZ_SECONDS:-60}"
timeout="${QPOLE_FUZZ_TIMEOUT:-10}"
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=(run_config study claims report_config golden csv checkpoint)

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
source "$root/scripts/ccache.sh"
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DQPOLE_FUZZ=ON -DQPOLE_BUILD_TESTS=OFF -DQPOLE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build "$dir" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
for t in "${targets[@]}"; do
  work="$dir/work/$t" findings="$dir/findings/$t"
  rm -rf "$work"
  mkdir -p "$work" "$findings"
  cp -r "$root/fuzz/corpus/$t/." "$work/"
  [[ -d "$root/fuzz/regressions/$t" ]] && cp -r "$root/fuzz/regressions/$t/." "$work/"
  start=$SECONDS
  if (cd "$findings" && "$dir/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout="$timeout" \
        -seed="${QPOLE_FUZZ_SEED:-1}" -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 "$work" >"$dir/fuzz_$t.log" 2>&1); then
    echo "fuzz: $t: no finding in $((SECONDS - start)) s ($(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$dir/fuzz_$t.log" | grep -o '[0-9]*$') inputs)"
  else
    echo "fuzz: $t: FINDING (log: $dir/fuzz_$t.log, input under $findings/)"
    tail -n 30 "$dir/fuzz_$t.log"
    failed+=("$t")
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz: findings in: ${failed[*]}" >&2
  exit 1
fi
