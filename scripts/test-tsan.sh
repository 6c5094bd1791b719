#!/usr/bin/env bash
# Builds the code that runs threads, and the tests that exercise them, with
# ThreadSanitizer (SOFTSERVO_TSAN=ON) in its own build directory, and runs
# those tests once. Any report fails the run — from a test program or from
# any process it started (`softservo run`, softservo-robot-server).
#
# The tests are those with the ctest label `threads` (each is a program of
# the same name, softservo_add_test): the acquisition thread and the log's
# writer thread (realtime_tests), the renderer's helper thread
# (test_sim_two_way_split, test_sim_render, test_sim_camera), the tcp_velocity
# driver's watchdog against softservo-robot-server (tcp_robot_tests), the ROS
# parts' publisher threads and receive-thread hand-overs through recording
# links (ros2_shared_rules_test). Only those programs and what they run are
# built: no benchmarks, no long whole-task tests, -O1 -g1 (line tables only),
# a unity build, as scripts/test-sanitized.sh does. The DDS and ROS libraries are not
# instrumented, so no test that starts a middleware is labelled `threads`.
#
# TSan writes its reports to files (log_path), one per process that has
# something to say, so a report in a child process is not lost in a pipe; the
# script prints them and fails. Suppressions: scripts/tsan.supp (system
# libraries only, each with its reason).
#
#   scripts/test-tsan.sh [BUILD_DIR]     (default: build-tsan)
#   JOBS=2 scripts/test-tsan.sh          (parallel build/test jobs)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-tsan}"
jobs="${JOBS:-2}"
started=$(date +%s)

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_UNITY_BUILD=ON \
  -DSOFTSERVO_TSAN=ON -DSOFTSERVO_BUILD_BENCH=OFF -DSOFTSERVO_BUILD_LONG_TESTS=OFF \
  -DSOFTSERVO_WITH_ROS=OFF >/dev/null  # roscpp is not instrumented; ROS 2's shared rules need no DDS peer

mapfile -t targets < <(ctest --test-dir "$build" -N -L '^threads$' | sed -n 's/^ *Test *#[0-9]*: *//p')
if [ "${#targets[@]}" -eq 0 ]; then
  echo "error: no test has the label 'threads'" >&2
  exit 1
fi
echo "ThreadSanitizer: ${targets[*]}"
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
built=$(date +%s)

reports="$PWD/$build/tsan-reports"
rm -rf "$reports"
mkdir -p "$reports"
# halt_on_error=0: every report of a run is written, not only the first;
# exitcode 66 fails the program that had one.
# OpenCV runs its loops on the calling thread in these test programs
# (tests/doctest_main.cpp): TSan cannot see how TBB, its backend, orders its
# workers with the caller.
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=0:exitcode=66:second_deadlock_stack=1:log_path=$reports/tsan:suppressions=$PWD/scripts/tsan.supp}"
status=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" -L '^threads$' || status=$?
shopt -s nullglob
found=("$reports"/tsan.*)
for f in "${found[@]}"; do
  echo "---- $f"
  cat "$f"
done
finished=$(date +%s)
echo "ThreadSanitizer: build $(((built - started) / 60)) min $(((built - started) % 60)) s," \
  "tests $(((finished - built) / 60)) min $(((finished - built) % 60)) s, ${#found[@]} report file(s)"
if [ "${#found[@]}" -gt 0 ]; then
  echo "error: ThreadSanitizer reported ${#found[@]} time(s) (above)" >&2
  exit 1
fi
exit "$status"
