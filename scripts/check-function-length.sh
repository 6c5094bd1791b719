#!/usr/bin/env bash
# Fails when a function in framework/ or sdk/ is longer than MAX_LINES lines
# (default 120, counting blank and comment lines from the signature to the
# closing brace): a function that long no longer reads as one step.
#
#   scripts/check-function-length.sh [BUILD_DIR] [MAX_LINES]
#
# It runs clang-tidy's readability-function-size (LineThreshold = MAX_LINES)
# on every translation unit of framework/ and sdk/ listed in
# BUILD_DIR/compile_commands.json (default build/), and on the headers of
# those trees they include. clang-tidy parses the code as the compiler does,
# so lambdas, templates and macros are measured right. Prints one line per
# function over the limit, longest first:
#
#   framework/src/run/loop.cpp:115: run_pipeline: 335 lines (limit 120)
#
# Exit 0: none over the limit; 1: some are; 2: clang-tidy is missing, there is
# no compilation database, or a file did not parse (a check that cannot read
# the code must not pass). JOBS (default 2) clang-tidy processes run at once.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
build=${1:-build}
limit=${2:-120}
jobs=${JOBS:-2}

command -v clang-tidy >/dev/null ||
  { echo "error: clang-tidy not found (scripts/install-deps.sh installs it)" >&2; exit 2; }
[[ -f $build/compile_commands.json ]] ||
  { echo "error: $build/compile_commands.json not found; configure first (cmake -S . -B $build)" >&2; exit 2; }
[[ $limit =~ ^[0-9]+$ ]] || { echo "error: MAX_LINES must be a positive integer, got '$limit'" >&2; exit 2; }

mapfile -t units < <(python3 - "$build/compile_commands.json" "$src" <<'PY'
import json, os, sys
db, src = sys.argv[1], sys.argv[2]
seen = set()
for e in json.load(open(db)):
    f = os.path.normpath(os.path.join(e.get("directory", ""), e["file"]))
    rel = os.path.relpath(f, src)
    if rel.split(os.sep)[0] in ("framework", "sdk") and rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
((${#units[@]})) || { echo "error: no framework/ or sdk/ sources in $build/compile_commands.json" >&2; exit 2; }

out=$(mktemp)
trap 'rm -f "$out"' EXIT
config="{Checks: '-*,readability-function-size', CheckOptions: [{key: readability-function-size.LineThreshold, value: $limit}]}"
# clang-tidy exits non-zero on a parse error; keep going and judge the output.
printf '%s\n' "${units[@]}" |
  xargs -P "$jobs" -I{} clang-tidy -p "$build" --quiet --config="$config" \
    --header-filter="^$src/(framework|sdk)/" {} >"$out" 2>/dev/null || true

python3 - "$out" "$src" "$limit" "${#units[@]}" <<'PY'
import os, re, sys
path, src, limit, count = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
warn = re.compile(r"^(.+?):(\d+):\d+: warning: function '([^']+)' exceeds")
note = re.compile(r"^(.+?):(\d+):\d+: note: (\d+) lines including")
error = re.compile(r"^(?:(.+?):(\d+):(\d+): )?(?:fatal )?error: (.*)")
long_functions, errors, current = {}, [], None
for line in open(path, errors="replace"):
    if m := error.match(line):
        errors.append(f"{os.path.relpath(m[1], src)}:{m[2]}:{m[3]}: {m[4]}" if m[1] else m[4])
    elif m := warn.match(line):
        current = (os.path.relpath(m[1], src), int(m[2]), m[3])
    elif (m := note.match(line)) and current:
        long_functions[current] = int(m[3])  # a header seen from many units counts once
        current = None
if errors:
    for e in dict.fromkeys(errors):
        print(f"error: clang-tidy could not parse: {e}", file=sys.stderr)
    sys.exit(2)
for (f, ln, name), n in sorted(long_functions.items(), key=lambda kv: (-kv[1], kv[0])):
    print(f"{f}:{ln}: {name}: {n} lines (limit {limit})")
verdict = f"{len(long_functions)} function(s)" if long_functions else "no function"
print(f"{verdict} over {limit} lines in framework/ and sdk/ ({count} translation units)")
sys.exit(1 if long_functions else 0)
PY
