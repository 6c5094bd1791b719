#!/usr/bin/env bash
# Outputs that cannot be written are never a success:
# each case must exit 1 with one first line "error: cannot write PATH: why".
#   config.toml a directory | summary.json a directory | log.csv on /dev/full
#   (ENOSPC at the header) | --out on a 64 KiB tmpfs (ENOSPC mid-run; needs
#   mount, else that case says so and is skipped).
set -uo pipefail
host=$1 config=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
failed=0

# expect NAME DIR FILE REASON: run into DIR, expect exit 1 and the error line.
expect() {
  local name=$1 dir=$2 file=$3 reason=$4
  "$host" run "$config" --out "$dir" --quiet >"$out/$name.stdout" 2>"$out/$name.stderr"
  local rc=$?
  local first
  first=$(head -n 1 "$out/$name.stderr")
  if [[ $rc -ne 1 ]]; then
    echo "FAIL $name: exit $rc, expected 1"; failed=1
  elif [[ $first != "error: cannot write $dir/$file: $reason"* ]]; then
    echo "FAIL $name: first line '$first'"; failed=1
  elif grep -q converged "$out/$name.stdout"; then
    echo "FAIL $name: a result line on stdout"; failed=1
  else
    echo "ok   $name: $first"
  fi
}

mkdir -p "$out/config-dir/config.toml"
expect config-dir "$out/config-dir" config.toml "Is a directory"

mkdir -p "$out/summary-dir/summary.json"
expect summary-dir "$out/summary-dir" summary.json "Is a directory"

if [[ -w /dev/full ]]; then
  mkdir -p "$out/dev-full" && ln -s /dev/full "$out/dev-full/log.csv"
  expect dev-full "$out/dev-full" log.csv "No space left on device"
else
  echo "skip dev-full: /dev/full is not writable here"
fi

mnt="$out/tmpfs"
mkdir -p "$mnt"
if mount -t tmpfs -o size=64k tmpfs "$mnt" 2>/dev/null; then
  trap 'umount "$mnt" 2>/dev/null' EXIT
  expect full-disk "$mnt/r" log.csv "No space left on device"
  umount "$mnt" && trap - EXIT
else
  echo "skip full-disk: mounting a tmpfs is not permitted here (CI runs as root and mounts one)"
fi
exit $failed
