#!/usr/bin/env bash
# The Broyden-against-narrow-LS figures of the shape tasks: for every
# configs/shape/X_ls.toml whose runs RUNS/X and RUNS/X_ls exist, plots the
# error norm ‖Δη‖ over time of both runs (log scale) and the robot's path
# ∑‖Δx‖ so far, into docs/figures/shape/X_ls_contrast.png, and prints a
# markdown table row per task (converged, time, path).
#
#   scripts/shape-ls-figures.sh [RUNS]        (default: runs/paper)
#
# scripts/experiments.sh runs the tasks and calls this. Needs gnuplot.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-runs/paper}
fig=docs/figures/shape
dat=$runs/shape-ls-figures  # the plotted series, beside (not inside) the runs
mkdir -p "$fig" "$dat"
echo "| task | Broyden: converged, time (s), robot path (mm) | narrow LS: outcome, time (s), robot path (mm) | path LS / Broyden |"
echo "|---|---|---|---|"
for ls in configs/shape/*_ls.toml; do
  name=$(basename "$ls" _ls.toml)
  [[ -f $runs/$name/log.csv && -f $runs/${name}_ls/log.csv ]] || { echo "skip $name: no runs in $runs" >&2; continue; }
  # per run: t, ‖Δη‖ (err0, err1, ...), the path so far (x0, x1, ...)
  for r in "$name" "${name}_ls"; do
    awk -F, '
      NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
      {
        e = 0; for (j = 0; ("err" j) in col; ++j) e += $col["err" j] ^ 2
        d = 0; for (j = 0; ("x" j) in col; ++j) { v = $col["x" j]; if (NR > 2) d += (v - prev[j]) ^ 2; prev[j] = v }
        path += sqrt(d)
        print $col["t"], sqrt(e), 1e3 * path
      }' "$runs/$r/log.csv" > "$dat/$r.dat"
  done
  gnuplot <<EOF2
set terminal pngcairo size 1000,700 font ",10" noenhanced
set output "$fig/${name}_ls_contrast.png"
set multiplot layout 2,1 title "$name: Broyden against the narrow-LS model (configs/shape/${name}_ls.toml)"
set logscale y
set ylabel "error norm ||eta - eta*||"
set grid
plot "$dat/$name.dat" using 1:2 with lines lw 2 title "Broyden", \
     "$dat/${name}_ls.dat" using 1:2 with lines lw 2 title "least squares, identified near the start (${name}_ls.toml)"
unset logscale y
set xlabel "time (s)"
set ylabel "robot path so far (mm)"
set key bottom right
set logscale y
plot "$dat/$name.dat" using 1:(\$3 > 0 ? \$3 : 1/0) with lines lw 2 title "Broyden", \
     "$dat/${name}_ls.dat" using 1:(\$3 > 0 ? \$3 : 1/0) with lines lw 2 title "least squares"
unset multiplot
EOF2
  python3 - "$runs/$name/summary.json" "$runs/${name}_ls/summary.json" "$dat/$name.dat" \
    "$dat/${name}_ls.dat" "$name" <<'PY'
import json, sys
b, l = (json.load(open(p)) for p in sys.argv[1:3])
pb, pl = (float(open(p).read().split("\n")[-2].split()[2]) for p in sys.argv[3:5])
def outcome(s):
    return ("converged, %.1f" % s["converge_time_s"]) if s.get("converged") else ("%s, –" % s.get("stop_reason", "?").split(":")[0])
print("| %s | %s, %.0f | %s, %.0f | %.1f× |" % (sys.argv[5], outcome(b), pb, outcome(l), pl, pl / pb))
PY
done
