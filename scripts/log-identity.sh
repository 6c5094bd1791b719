#!/usr/bin/env bash
# The identity check of the run outputs: every pipeline listed in
# tests/identity/logs.sha256 is run in virtual time with the given build's
# host, and the SHA-256 of its log.csv must be the one recorded there. A
# change that means to keep the method's results (a refactoring, a new
# option that is off by default, more features than axes elsewhere) keeps
# every log.csv byte for byte; one that means to change them re-records the
# list and says why in its commit.
#
#   scripts/log-identity.sh [BUILD_DIR]            # check (default build/)
#   scripts/log-identity.sh [BUILD_DIR] --record   # rewrite tests/identity/logs.sha256
#
# Logs depend on the compiler and its flags (floating point): the list is
# recorded with the project's own build (scripts/build.sh: GCC, RelWithDebInfo).
# JOBS (default 2) runs at once. Exit 0: all identical; 1: some differ (each
# named, with both hashes); 2: usage, or a run that did not start.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mode=${2:-check}
list=tests/identity/logs.sha256
host=$build/bin/softservo
[[ -x $host ]] || { echo "error: $host not found: build first" >&2; exit 2; }
jobs=${JOBS:-2}
work=$(mktemp -d "${TMPDIR:-/tmp}/softservo-identity.XXXXXX")
trap 'rm -rf "$work"' EXIT

if [[ $mode == --record ]]; then
  configs=$(ls configs/*.toml configs/paper/*.toml configs/shape/*.toml | grep -v '\.params\.toml$')
elif [[ $mode == check ]]; then
  [[ -f $list ]] || { echo "error: $list not found" >&2; exit 2; }
  configs=$(awk '{print $2}' "$list")
else
  echo "error: usage: scripts/log-identity.sh [BUILD_DIR] [--record]" >&2
  exit 2
fi

run_one() {  # config -> "hash config" on stdout, or exit 2
  local config=$1 dir
  dir="$work/$(echo "$config" | tr '/' '_')"
  "$host" run "$config" --quiet --out "$dir" >/dev/null 2>"$dir.err" || [[ $? -eq 1 ]] ||
    { echo "error: $config: softservo run failed: $(head -n 1 "$dir.err")" >&2; return 2; }
  printf '%s  %s\n' "$(sha256sum "$dir/log.csv" | cut -d' ' -f1)" "$config"
}
export -f run_one
export host work
got=$(printf '%s\n' $configs | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {} | sort -k2) ||
  { echo "error: a run did not complete" >&2; exit 2; }

if [[ $mode == --record ]]; then
  printf '%s\n' "$got" >"$list"
  echo "recorded $(wc -l <"$list") logs in $list"
  exit 0
fi
differ=$(join -1 2 -2 2 <(sort -k2 "$list") <(printf '%s\n' "$got") | awk '$2 != $3 {print $1 ": recorded " $2 ", now " $3}')
if [[ -n $differ ]]; then
  printf '%s\n' "$differ"
  echo "$(printf '%s\n' "$differ" | wc -l) of $(wc -l <"$list") logs differ from $list" >&2
  exit 1
fi
echo "$(wc -l <"$list") logs identical to $list"
