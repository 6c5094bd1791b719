#!/usr/bin/env bash
# The first quick-start command: install, build, run the default simulated
# task, print its result and write its figures.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
config=configs/sim_point_2dof.toml
[ -f "$config" ] || config=configs/linear_point_2dof.toml
out=runs/quickstart
status=0
# --force: a quick start run again replaces its earlier run (and report/).
build/bin/softservo run "$config" --out "$out" --snapshot --force || status=$?
build/bin/softservo report "$out" --out "$out/report" || true
echo "figures and report: $out/report/ (first and last camera frames: $out/first.png, $out/last.png)"
exit $status
