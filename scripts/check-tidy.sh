#!/usr/bin/env bash
# Fails on any clang-tidy finding in framework/, sdk/, plugins/ or tools/:
# the checks of the repository's .clang-tidy (bug patterns, needless copies,
# missing overrides, functions over 80 lines, ...).
#
#   scripts/check-tidy.sh [BUILD_DIR] [FILE...]
#
# With FILEs (sources of those trees, as listed in the database) only those
# units are linted: a quick look at what one changed.
#
# It runs clang-tidy on every translation unit of those trees listed in
# BUILD_DIR/compile_commands.json (default build/; generated sources under
# the build tree are not ours to lint), and on the headers of those trees
# they include; a header seen from many units is reported once. clang-tidy
# parses the code as the compiler does, so lambdas, templates and macros are
# measured right. Prints one line per finding, sorted by file:
#
#   plugins/sim/src/solver.cpp:81:15: bugprone-misplaced-widening-cast: either cast from ...
#   sdk/src/csv.cpp:134:14: readability-function-size: next: 93 lines (limit 80)
#
# A function over the line limit that is listed in
# scripts/tidy-long-functions.txt (path:function), or a finding of a check
# listed there for its file (path:check-name), is printed as "allowed" and
# does not fail the check; an entry that no longer matches anything does,
# so the list only shrinks.
#
# Exit 0: no finding; 1: some; 2: clang-tidy is missing, there is no
# compilation database, or a file did not parse (a check that cannot read the
# code must not pass). JOBS (default 2) clang-tidy processes run at once.
# The compiler's own warnings (clang-diagnostic-*) are the build's business,
# not this check's: the build is GCC's, clang would warn differently.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
build=${1:-build}
shift $(($# > 0 ? 1 : 0))
jobs=${JOBS:-2}
allow=scripts/tidy-long-functions.txt

command -v clang-tidy >/dev/null ||
  { echo "error: clang-tidy not found (scripts/install-deps.sh installs it)" >&2; exit 2; }
[[ -f $build/compile_commands.json ]] ||
  { echo "error: $build/compile_commands.json not found; configure first (cmake -S . -B $build)" >&2; exit 2; }
[[ -f .clang-tidy ]] || { echo "error: .clang-tidy not found at the repository root" >&2; exit 2; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "error: JOBS must be a positive integer, got '$jobs'" >&2; exit 2; }

trees="framework|sdk|plugins|tools"
mapfile -t units < <(python3 - "$build/compile_commands.json" "$src" "$@" <<'PY'
import json, os, sys
db, src, only = sys.argv[1], sys.argv[2], {os.path.normpath(f) for f in sys.argv[3:]}
seen = set()
for e in json.load(open(db)):
    f = os.path.normpath(os.path.join(e.get("directory", ""), e["file"]))
    rel = os.path.relpath(f, src)
    if rel.split(os.sep)[0] in ("framework", "sdk", "plugins", "tools") and rel not in seen and (not only or rel in only):
        seen.add(rel)
        print(rel)
PY
)
((${#units[@]})) || { echo "error: no framework/, sdk/, plugins/ or tools/ sources in $build/compile_commands.json" >&2; exit 2; }

logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
# One log per unit (so two processes' lines never interleave), ending with
# clang-tidy's exit status: non-zero means the unit did not parse.
# -Wno-error: the database may carry -Werror, and a warning clang has but GCC
# has not must not read as a parse failure.
printf '%s\n' "${units[@]}" |
  xargs -P "$jobs" -I{} sh -c \
    'log="$3/$(printf %s "$1" | tr / _).log"
     clang-tidy -p "$2" --quiet --header-filter="$4" \
       --extra-arg=-Wno-error --extra-arg=-Wno-unknown-warning-option "$1" >"$log" 2>&1
     echo "exit status $?" >>"$log"' \
    _ {} "$build" "$logs" "^$src/($trees)/"

python3 - "$logs" "$src" "$allow" "$#" "${units[@]}" <<'PY'
import glob, os, re, sys
logs, src, allow_path, subset, units = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] != "0", sys.argv[5:]
count = len(units)
diag = re.compile(r"^(.+?):(\d+):(\d+): (warning|error): (.*?)(?: \[([\w.,-]+)\])?$")
size_note = re.compile(r"^.+?:\d+:\d+: note: (\d+) lines including .*\(threshold (\d+)\)")
fatal = re.compile(r"^(?:\S+: )?(?:fatal )?error: (.*)")
too_long = re.compile(r"function '([^']+)' exceeds")

allowed = {}
for n, line in enumerate(open(os.path.join(src, allow_path)), 1):
    entry = line.split("#", 1)[0].strip()
    if entry:
        if ":" not in entry:
            print(f"error: {allow_path}:{n}:1: expected path:function, got '{entry}'", file=sys.stderr)
            sys.exit(2)
        allowed[entry] = False  # becomes True when the function is still over

findings, long_functions, unparsed = {}, {}, []
for log in sorted(glob.glob(os.path.join(logs, "*.log"))):
    lines = open(log, errors="replace").read().splitlines()
    status = lines.pop() if lines else "exit status 1"
    current = None
    for line in lines:
        if m := diag.match(line):
            path, ln, col, level, msg, check = m.groups()
            rel = os.path.relpath(path, src)
            if level == "error" or check is None:
                unparsed.append(f"{rel}:{ln}:{col}: {msg}")
            elif check == "readability-function-size" and (f := too_long.search(msg)):
                current = (rel, int(ln), f[1])
            elif not check.startswith("clang-diagnostic-"):
                findings[(rel, int(ln), int(col), check)] = msg
        elif (m := size_note.match(line)) and current:
            long_functions[current] = (int(m[1]), int(m[2]))
            current = None
        elif m := fatal.match(line):
            unparsed.append(m[1])
    if status != "exit status 0" and not unparsed:
        unparsed.append(f"{os.path.basename(log)}: clang-tidy {status}")

if unparsed:
    for e in dict.fromkeys(unparsed):
        print(f"error: clang-tidy could not parse: {e}", file=sys.stderr)
    sys.exit(2)

failed = 0
for (f, ln, col, check), msg in sorted(findings.items()):
    key = f"{f}:{check}"
    if key in allowed:
        allowed[key] = True
        print(f"{f}:{ln}:{col}: allowed: {check}: {msg} ({allow_path})")
    else:
        print(f"{f}:{ln}:{col}: {check}: {msg}")
        failed += 1
for (f, ln, name), (n, limit) in sorted(long_functions.items()):
    key = f"{f}:{name}"
    if key in allowed:
        allowed[key] = True
        print(f"{f}:{ln}: allowed: {name}: {n} lines (limit {limit}; {allow_path})")
    else:
        print(f"{f}:{ln}: readability-function-size: {name}: {n} lines (limit {limit})")
        failed += 1
for key, still_over in allowed.items():
    # Linting a few units says nothing of an entry in a file not among them.
    if not still_over and (not subset or key.rsplit(":", 1)[0] in units):
        print(f"{allow_path}: {key} is no longer found: remove its entry")
        failed += 1
print(f"{failed} finding(s) in framework/, sdk/, plugins/ and tools/ ({count} translation units)")
sys.exit(1 if failed else 0)
PY
