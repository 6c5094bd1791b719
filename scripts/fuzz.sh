#!/usr/bin/env bash
# Runs one libFuzzer target of tests/fuzz/ for FUZZ_SECONDS seconds (default
# 60), with AddressSanitizer and UndefinedBehaviorSanitizer, starting from
# its kept regression inputs (and, for pipeline_file, every pipeline file in
# configs/ as seeds; for study_file, every study in configs/studies/). The
# fuzzer runs in the project root, where study files find their pipelines. Builds it first in its own small tree
# (build-fuzz-TARGET/, or $2) with clang from Debian (scripts/install-deps.sh
# installs clang-14 and libclang-rt-14-dev). Exit 0: no finding. Otherwise
# the failing input is left in the build tree and its path printed: keep it
# in tests/fuzz/TARGET/regressions/ so that the ctest
# TARGET_fuzz_regressions replays it from then on.
#
#   scripts/fuzz.sh robot_protocol|pipeline_file|study_file [BUILD_DIR]
#   FUZZ_SECONDS=600 scripts/fuzz.sh pipeline_file
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-}
if [ -z "$target" ] || [ ! -f "tests/fuzz/$target/CMakeLists.txt" ]; then
  echo "error: usage: scripts/fuzz.sh TARGET [BUILD_DIR]; TARGET is one of: $(ls tests/fuzz | grep -v '\.' | tr '\n' ' ')" >&2
  exit 2
fi
build=${2:-build-fuzz-${target//_/-}}
seconds=${FUZZ_SECONDS:-60}
clangxx=$(command -v clang++-14 || command -v clang++ || true)
if [ -z "$clangxx" ]; then
  echo "error: clang++ not found (run scripts/install-deps.sh)" >&2
  exit 2
fi
cmake -S "tests/fuzz/$target" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$clangxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON >/dev/null  # one unit per batch: 59 -> 36 s for pipeline_file
cmake --build "$build" -j2 --target "${target}_fuzzer"
corpus="$build/corpus"
mkdir -p "$corpus" "$build/findings"
cp -n "tests/fuzz/$target/regressions/"* "$corpus/" 2>/dev/null || true
if [ "$target" = pipeline_file ]; then  # the ready pipelines as seeds
  find configs -name '*.toml' | while read -r f; do cp -n "$f" "$corpus/seed-${f//\//-}"; done
fi
if [ "$target" = study_file ]; then  # the ready studies as seeds
  find configs/studies -name '*.toml' | while read -r f; do cp -n "$f" "$corpus/seed-${f//\//-}"; done
fi
echo "fuzzing $target for ${seconds} s"
# -rss_limit_mb: a huge input must be refused, not grown into; -timeout: a
# slow input is a finding (a hang in the host).
if "$build/${target}_fuzzer" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 -timeout=10 \
     -artifact_prefix="$build/findings/" "$corpus" > "$build/fuzz.log" 2>&1; then
  grep -E "^(stat::number_of_executed_units|stat::new_units_added|Done)" "$build/fuzz.log" || tail -n 3 "$build/fuzz.log"
  echo "$target fuzz: no finding in ${seconds} s"
else
  tail -n 40 "$build/fuzz.log" >&2
  echo "error: $target fuzz found a failing input: $(ls "$build"/findings/* 2>/dev/null | head -n 1)" \
       "(copy it into tests/fuzz/$target/regressions/)" >&2
  exit 1
fi
