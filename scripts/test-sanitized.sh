#!/usr/bin/env bash
# Builds what handles untrusted input and memory — the SDK, the host, every
# plugin, and the unit, fault, fuzz and conformance tests (conformance runs
# every plugin library through its checks) — with AddressSanitizer +
# UndefinedBehaviorSanitizer (SOFTSERVO_SANITIZE=ON)
# in its own build directory, and runs those tests once. Any sanitizer report
# fails the run (UBSan does not recover; ASan aborts on the first error).
#
# Lean on purpose (CI runs it after the normal suite, on 2 cores):
#   * the long runs of whole tasks — the paper's experiments and the whole-task
#     sim/vision runs (label `long`) — are neither built nor run
#     (SOFTSERVO_BUILD_LONG_TESTS=OFF); the normal build runs them;
#   * neither are the method, simulator, vision and real-time suites, nor the
#     packaging tests (install, scaffold): they prove behaviour, not memory
#     (tests/CMakeLists.txt);
#   * no benchmarks (SOFTSERVO_BUILD_BENCH=OFF);
#   * -O1 -g1: ASan's recommended optimisation, and line tables only (stack
#     traces keep function, file and line) — far less to compile and link
#     than -O2 -g;
#   * a unity build (CMAKE_UNITY_BUILD: each target's sources compiled in
#     batches of 8, so Eigen, OpenCV and fmt are parsed once a batch, not once
#     a file). The normal build stays one unit a file: it is the one whose
#     warnings and clang-tidy findings are judged file by file, and the one
#     that proves each file includes what it uses.
#
#   scripts/test-sanitized.sh [BUILD_DIR]     (default: build-asan)
#   JOBS=2 scripts/test-sanitized.sh          (parallel build/test jobs)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
jobs="${JOBS:-2}"

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_UNITY_BUILD=ON \
  -DSOFTSERVO_SANITIZE=ON -DSOFTSERVO_BUILD_BENCH=OFF -DSOFTSERVO_BUILD_LONG_TESTS=OFF \
  -DSOFTSERVO_WITH_ROS=OFF -DSOFTSERVO_WITH_ROS2=OFF \
  >/dev/null  # the ros and ros2 tests are behaviour tests (normal build); roscpp and Cyclone DDS are not instrumented
cmake --build "$build" -j "$jobs"

# Every finding is fatal. Stacks are unwound by frame pointer (the build keeps
# them: -fno-omit-frame-pointer), the fast default.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Leaks inside system GUI libraries (the --pick window test) are theirs.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE long
