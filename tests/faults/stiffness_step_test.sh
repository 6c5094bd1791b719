#!/usr/bin/env bash
# Stiffness ×2 mid-run: the gel phantom of configs/faults/sim_stiffness_x2.toml
# doubles its Young modulus 5 s into the task. The fault must really be
# injected, must really disturb the task (the feature jumps by more than the
# 1 px tolerance in the cycle after it), and the task must still converge.
set -euo pipefail
host=$1 config=$2 out=$3
rm -rf "$out"
"$host" run "$config" --out "$out" --quiet
grep -q '"faults_injected": 1' "$out/summary.json" || { echo "the stiffness fault was not injected"; exit 1; }
grep -q '"converged": true' "$out/summary.json" || { echo "did not converge after the stiffness step"; exit 1; }
# Largest one-cycle step of η = (eta0, eta1), and when it happened.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  NR > 2 { d = sqrt(($col["eta0"] - a) ^ 2 + ($col["eta1"] - b) ^ 2); if (d > best) { best = d; at = $col["t"] } }
  { a = $col["eta0"]; b = $col["eta1"] }
  END { printf "largest one-cycle step of eta: %.3f px at t = %s s\n", best, at
        if (best < 2.0 || at < 4.99 || at > 5.02) { print "the stiffness step did not disturb the task at 5 s"; exit 1 } }' \
  "$out/log.csv"
