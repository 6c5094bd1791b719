#!/usr/bin/env bash
# Builds the whole tree with AddressSanitizer + UndefinedBehaviorSanitizer
# (SOFTSERVO_SANITIZE=ON) in its own build directory and runs the test suite
# once. Any sanitizer report fails the run (UBSan does not recover; ASan
# aborts on the first error). Tests labelled `long` are skipped.
#
#   scripts/test-sanitized.sh [BUILD_DIR]     (default: build-asan)
#   JOBS=2 scripts/test-sanitized.sh          (parallel build/test jobs)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
jobs="${JOBS:-2}"

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSOFTSERVO_SANITIZE=ON \
  -DSOFTSERVO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs"

# The host dlopen()s plugins; keep their symbols for readable reports, and
# make every finding fatal.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:fast_unwind_on_malloc=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Leaks inside system GUI libraries (the --pick window test) are theirs.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE long
