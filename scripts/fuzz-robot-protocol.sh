#!/usr/bin/env bash
# Runs the libFuzzer target of the robot protocol decoder
# (tests/fuzz/robot_protocol) for FUZZ_SECONDS seconds (default 60), with
# AddressSanitizer and UndefinedBehaviorSanitizer, starting from the kept
# regression inputs. Builds it first in its own small tree (build-fuzz-protocol/,
# or $1) with clang from Debian (scripts/install-deps.sh installs clang-14 and
# libclang-rt-14-dev). Exit 0: no finding. Otherwise the crashing input is left
# in the build tree and its path printed: keep it in
# tests/fuzz/robot_protocol/regressions/ so that the ctest
# robot_protocol_fuzz_regressions replays it from then on.
#
#   scripts/fuzz-robot-protocol.sh [BUILD_DIR]     FUZZ_SECONDS=600 scripts/fuzz-robot-protocol.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-fuzz-protocol}
seconds=${FUZZ_SECONDS:-60}
clangxx=$(command -v clang++-14 || command -v clang++ || true)
if [ -z "$clangxx" ]; then
  echo "error: clang++ not found (run scripts/install-deps.sh)" >&2
  exit 2
fi
cmake -S tests/fuzz/robot_protocol -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$clangxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j2 --target robot_protocol_fuzzer
corpus="$build/corpus"
mkdir -p "$corpus" "$build/findings"
cp -n tests/fuzz/robot_protocol/regressions/* "$corpus/" 2>/dev/null || true
echo "fuzzing the robot protocol decoder for ${seconds} s"
if "$build/robot_protocol_fuzzer" -max_total_time="$seconds" -print_final_stats=1 \
     -artifact_prefix="$build/findings/" "$corpus" > "$build/fuzz.log" 2>&1; then
  grep -E "^(stat::number_of_executed_units|stat::new_units_added|Done)" "$build/fuzz.log" || tail -n 3 "$build/fuzz.log"
  echo "robot protocol fuzz: no finding in ${seconds} s"
else
  tail -n 40 "$build/fuzz.log" >&2
  echo "error: robot protocol fuzz found a failing input: $(ls "$build"/findings/* 2>/dev/null | head -n 1)" \
       "(copy it into tests/fuzz/robot_protocol/regressions/)" >&2
  exit 1
fi
