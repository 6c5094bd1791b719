#!/usr/bin/env bash
# Proves that a change of the host or the plugins kept behaviour: runs every
# virtual-clock pipeline of configs/ with a binary, and compares two such sets
# of run outputs cell by cell.
#
#   scripts/compare-runs.sh record BIN OUT_DIR
#       runs each pipeline below with BIN (a build's bin/softservo) into
#       OUT_DIR/<name>/ (config.toml, log.csv, summary.json), two at a time.
#   scripts/compare-runs.sh compare BEFORE_DIR AFTER_DIR [REL_TOL]
#       for each run: every log.csv column of BEFORE must be in AFTER with the
#       same values (AFTER may add columns), and summary.json must agree
#       except for its wall-time and timing fields. REL_TOL = 0 (the default)
#       asks for identical text; a positive REL_TOL (e.g. 1e-6) accepts
#       |a - b| <= REL_TOL * max(|a|, |b|, 1) per number. Exit 0 when all agree.
#
# Typical use, before and after a refactoring:
#   git worktree add ../before <base> && (cd ../before && scripts/build.sh)
#   scripts/compare-runs.sh record ../before/build/bin/softservo runs/before
#   scripts/compare-runs.sh record build/bin/softservo runs/after
#   scripts/compare-runs.sh compare runs/before runs/after
set -euo pipefail
cd "$(dirname "$0")/.."

# Every pipeline that runs in virtual time to its own stop.
pipelines=(
  configs/linear_point_2dof.toml
  configs/sim_point_2dof.toml
  configs/sim_point_2dof_vision.toml
  configs/faults/sim_stiffness_x2.toml
  configs/paper/fig08_b1.toml configs/paper/fig08_b2.toml configs/paper/fig08_ls.toml
  configs/paper/fig10_b2.toml configs/paper/fig10_hw1.toml configs/paper/fig10_hw2.toml
  configs/paper/fig11a.toml configs/paper/fig11b.toml
  configs/paper/fig15a.toml configs/paper/fig15b.toml
)

usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

record() {
  local bin=$1 out=$2
  [[ -x $bin ]] || { echo "error: $bin is not an executable" >&2; exit 2; }
  mkdir -p "$out"
  printf '%s\n' "${pipelines[@]}" | xargs -P 2 -I{} sh -c '
    name=$(basename "$3" .toml)
    "$1" run "$3" --quiet --force --out "$2/$name" >/dev/null 2>"$2/$name.stderr"
    echo "$name: exit $?"' _ "$bin" "$out" {}
}

compare() {
  local before=$1 after=$2 tol=${3:-0}
  python3 - "$before" "$after" "$tol" "${pipelines[@]}" <<'PY'
import csv, json, math, os, sys

before, after, tol = sys.argv[1], sys.argv[2], float(sys.argv[3])
names = [os.path.basename(p)[:-5] for p in sys.argv[4:]]
# summary.json fields that depend on the machine, not on the run
TIMING = {"wall_time_s", "cycle_time_us", "jitter_us", "deadline_misses", "overruns", "realtime"}

def same(a, b):
    if a == b:
        return True
    if tol <= 0:
        return False
    try:
        x, y = float(a), float(b)
    except (TypeError, ValueError):
        return False
    if math.isnan(x) and math.isnan(y):
        return True
    return abs(x - y) <= tol * max(abs(x), abs(y), 1.0)

def same_json(a, b, path):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in a:
            if k in TIMING:
                continue
            if k not in b:
                return f"{path}{k}: missing after"
            r = same_json(a[k], b[k], f"{path}{k}.")
            if r:
                return r
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{path[:-1]}: length {len(a)} -> {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            r = same_json(x, y, f"{path}{i}.")
            if r:
                return r
        return None
    return None if same(a, b) else f"{path[:-1]}: {a!r} -> {b!r}"

def compare_log(a_path, b_path):
    with open(a_path) as fa, open(b_path) as fb:
        ra, rb = csv.reader(fa), csv.reader(fb)
        ha, hb = next(ra), next(rb)
        missing = [c for c in ha if c not in hb]
        if missing:
            return f"columns gone: {missing}"
        idx = [hb.index(c) for c in ha]
        rows = 0
        for rows, (la, lb) in enumerate(zip(ra, rb), 1):
            for j, i in enumerate(idx):
                if not same(la[j], lb[i]):
                    return f"row {rows}, column {ha[j]}: {la[j]} -> {lb[i]}"
        rest_a, rest_b = sum(1 for _ in ra), sum(1 for _ in rb)
        if rest_a or rest_b:
            return f"row count differs after row {rows} ({rest_a} vs {rest_b} more)"
        return None

bad = 0
for n in names:
    a, b = os.path.join(before, n), os.path.join(after, n)
    problems = []
    for f in ("log.csv", "summary.json"):
        if not os.path.exists(os.path.join(a, f)) or not os.path.exists(os.path.join(b, f)):
            problems.append(f"{f} missing")
    if not problems:
        r = compare_log(os.path.join(a, "log.csv"), os.path.join(b, "log.csv"))
        if r:
            problems.append("log.csv " + r)
        with open(os.path.join(a, "summary.json")) as fa, open(os.path.join(b, "summary.json")) as fb:
            r = same_json(json.load(fa), json.load(fb), "")
        if r:
            problems.append("summary.json " + r)
    print(f"{n}: {'same' if not problems else 'DIFFERENT: ' + '; '.join(problems)}")
    bad += bool(problems)
print(f"{len(names) - bad} passed, {bad} failed")
sys.exit(1 if bad else 0)
PY
}

case "${1:-}" in
  record) [[ $# -eq 3 ]] || usage; record "$2" "$3" ;;
  compare) [[ $# -ge 3 && $# -le 4 ]] || usage; compare "$2" "$3" "${4:-0}" ;;
  *) usage ;;
esac
