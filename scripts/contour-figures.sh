#!/usr/bin/env bash
# The figures of the contour shape tasks (configs/shape/contour_*.toml): for
# each task, the camera image at the start and at the end of its run with
# the tracked outline (green) and the target outline (magenta, dashed) drawn
# over it, into docs/figures/contour_tasks/<task>.png.
#
#   scripts/contour-figures.sh [BUILD_DIR] [RUNS_DIR] [TASK...]   (default: build, runs/contour, every task)
#
# (TASK: a config's name, contour_beam_s_bend; only those are made again.)
# The target outline is the tracked outline s(T) of the probe run the
# target was recorded from: each config's header names its command,
# `softservo find-target CONFIG V T`, which this script runs again with
# `--out` (so the probe's log.csv is kept). The task itself runs with
# `--record` (its raw camera frames); the start is its first frame and log
# row, the end its last. Needs gnuplot (pngcairo, with PNG image input).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-runs/contour}
shift $(( $# < 2 ? $# : 2 ))
exe=$build/bin/softservo
[[ -x $exe ]] || { echo "error: $exe not found (build first)" >&2; exit 2; }
out=docs/figures/contour_tasks
mkdir -p "$runs" "$out"

# The tracked points of one log row (first or last) as "u v" lines, closed
# outlines with the first point repeated at the end.
outline() {  # LOG first|last closed|open
  awk -F, -v which="$2" -v shape="$3" '
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /^s[0-9]+$/) col[substr($i, 2) + 0] = i; next }
    which == "first" && NR == 2 { row = $0 }
    which == "last" { row = $0 }
    END {
      n = split(row, f, ",")
      k = 0
      while (k in col) ++k
      k = int(k / 2)
      for (j = 0; j < k; ++j) print f[col[2 * j]], f[col[2 * j + 1]]
      if (shape == "closed") print f[col[0]], f[col[1]]
    }' "$1"
}

configs=()
if [[ $# -gt 0 ]]; then
  for task in "$@"; do configs+=("configs/shape/$task.toml"); done
else
  configs=(configs/shape/contour_*.toml)
fi
for config in "${configs[@]}"; do
  [[ -f $config ]] || { echo "error: $config not found" >&2; exit 2; }
  name=$(basename "$config" .toml)
  probe=$(grep -o 'softservo find-target [^ ]* "[^"]*" [0-9.]*' "$config" | head -n 1) ||
    { echo "error: $config names no find-target command in its header" >&2; exit 2; }
  velocity=$(sed 's/.*"\(.*\)".*/\1/' <<<"$probe")
  seconds=${probe##* }
  shape=closed
  grep -q '^outline *= *"open"' "$config" && shape=open
  echo "== $name: probe $velocity for $seconds s, then the task"
  rm -rf "$runs/${name}_target" "$runs/$name" "$runs/${name}_frames"
  FPS=30 "$exe" find-target "$config" "$velocity" "$seconds" --out "$runs/${name}_target" >/dev/null
  "$exe" run "$config" --quiet --record "$runs/${name}_frames" --out "$runs/$name" ||
    echo "$name: exit status $? (did not converge)"
  outline "$runs/${name}_target/log.csv" last "$shape" >"$runs/$name.target.dat"
  outline "$runs/$name/log.csv" first "$shape" >"$runs/$name.start.dat"
  outline "$runs/$name/log.csv" last "$shape" >"$runs/$name.end.dat"
  first=$runs/${name}_frames/$(sed -n 2p "$runs/${name}_frames/index.csv" | cut -d, -f3)
  last=$runs/${name}_frames/$(tail -n 1 "$runs/${name}_frames/index.csv" | cut -d, -f3)
  t_end=$(tail -n 1 "$runs/$name/log.csv" | cut -d, -f1)
  # The window around every outline, with a margin, in image pixels.
  read -r u0 u1 v0 v1 < <(cat "$runs/$name".{target,start,end}.dat | awk '
    NR == 1 { a = $1; b = $1; c = $2; d = $2 }
    { a = $1 < a ? $1 : a; b = $1 > b ? $1 : b; c = $2 < c ? $2 : c; d = $2 > d ? $2 : d }
    END { m = 40; printf "%d %d %d %d\n", a - m, b + m, c - m, d + m }')
  width=$(( (u1 - u0) * 2 )) height=$(( (v1 - v0) * 2 + 60 ))
  gnuplot <<EOF2
set terminal pngcairo size $((2 * width + 40)),$height font ",11" noenhanced
set output "$out/$name.png"
set multiplot layout 1,2 title "$name: tracked outline (green) and target outline (magenta, dashed)"
unset key
unset xtics
unset ytics
set size ratio -1
set xrange [$u0:$u1]
set yrange [$v1:$v0]
set title "start (t = 0 s)"
plot "$first" binary filetype=png flipy with rgbimage, \
     "$runs/$name.start.dat" using 1:2 with linespoints lw 1.5 pt 7 ps 0.5 lc rgb "#00c000", \
     "$runs/$name.target.dat" using 1:2 with lines lw 2.5 dt 2 lc rgb "#ff00ff"
set title "end (t = $t_end s)"
plot "$last" binary filetype=png flipy with rgbimage, \
     "$runs/$name.end.dat" using 1:2 with linespoints lw 1.5 pt 7 ps 0.5 lc rgb "#00c000", \
     "$runs/$name.target.dat" using 1:2 with lines lw 2.5 dt 2 lc rgb "#ff00ff"
unset multiplot
EOF2
  echo "wrote $out/$name.png"
done
