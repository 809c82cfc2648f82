#!/usr/bin/env bash
# The test suite under sanitizers, each in its own build directory.
#
#   bash scripts/sanitize.sh asan   # whole suite, -fsanitize=address,undefined
#   bash scripts/sanitize.sh tsan   # the sweep tests (--jobs 2) and the vector env under ThreadSanitizer
#   bash scripts/sanitize.sh        # both
#
# Any sanitizer report fails the run: UBSan and TSan halt on the first error,
# ASan's leak check is on. Builds at -O1 -g (fast to build, readable stacks),
# without benchmarks. Build directories: $QPOLE_SANITIZE_DIR (default
# build-sanitize/) holding asan/ and tsan/; ccache is used when installed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
base="${QPOLE_SANITIZE_DIR:-$root/build-sanitize}"
jobs="$(nproc)"
modes=("$@")
[[ ${#modes[@]} -eq 0 ]] && modes=(asan tsan)

source "$root/scripts/ccache.sh"

configure() {  # configure DIR FLAGS
  cmake -S "$root" -B "$1" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS="$2 -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="$2" -DCMAKE_SHARED_LINKER_FLAGS="$2" \
    -DQPOLE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
}

for mode in "${modes[@]}"; do
  start=$SECONDS
  case "$mode" in
    asan)
      dir="$base/asan"
      configure "$dir" "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
      cmake --build "$dir" -j"$jobs"
      # Child processes (the qpole binary run by the shell tests) inherit these.
      export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
      export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
      # Left out here: the Rainbow learning test (a learning outcome, over 20
      # minutes under ASan on 2 cores; the same code runs under ASan in
      # rainbow_test with every component on), the full-size tunings of
      # tuned_preset_test and tuned_dqn_preset_test (their code runs under
      # ASan in tune_test and tune_cli_test), python_test, run next, and the
      # packaging tests (label packaging: pip, mypy and Sphinx over the
      # package, which would build and install an ASan module).
      (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 1200 -LE '^packaging$' \
        -E '^(python_test|tuned_preset_test|tuned_dqn_preset_test|Presets\.TunedRainbowSolvesCartPoleInFourOfFiveSeeds)$')
      # The Python module under ASan: /usr/bin/python3 is not instrumented, so
      # the sanitizer runtimes must be preloaded, and leak checking is off for
      # this one test (CPython keeps objects alive until exit by design).
      (cd "$dir" && LD_PRELOAD="$(c++ -print-file-name=libasan.so):$(c++ -print-file-name=libubsan.so)" \
        ASAN_OPTIONS="detect_leaks=0:strict_string_checks=1" \
        ctest --output-on-failure --timeout 1200 -R '^python_test$')
      ;;
    tsan)
      dir="$base/tsan"
      configure "$dir" "-fsanitize=thread"
      cmake --build "$dir" -j"$jobs" --target qpole sweep_test env_test
      export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
      # The sweep's own tests (threads in-process), the CLI sweep test
      # (--jobs 1 vs --jobs 2, kill -9 and resume) and the vector env's
      # worker pool (spinning and blocking workers, any thread count).
      (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 1200 \
         -R '^(SweepTest\.|sweep_cli_test$|VectorCartPoleTest\.)')
      ;;
    *)
      echo "sanitize: unknown mode '$mode' (allowed: asan, tsan)" >&2
      exit 2
      ;;
  esac
  echo "sanitize: $mode passed in $((SECONDS - start)) s"
done
