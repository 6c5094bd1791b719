#!/usr/bin/env bash
# Compares the online Jacobian estimators (broyden, rls, sliding_window,
# ensemble) and the exact-Jacobian reference sim.oracle on paper pipelines,
# noise-free and with pixel noise, and writes a table and a figure:
#
#   scripts/compare-estimators.sh [BUILD_DIR] [NOISE_PX] [PIPELINE...]
#       defaults: build, 0.5, and the default task, fig08_b2, fig11a, fig15a
#
# Each pipeline runs as it is, with only its [estimator] table's `plugin`
# changed (and `gain`, which only broyden and ensemble declare, dropped for
# the others); its initialisation phase, filter and every other key stay.
# sim.oracle keeps none of the table's keys: without `points` it computes
# Â = (∂η/∂s)(∂s/∂x) for whatever features the pipeline has. The
# noisy variant adds `--set world.camera.noise_px=NOISE_PX` and nothing else.
# Runs go two at a time into runs/estimators/; the table and the figure into
# docs/figures/estimators/ (table.md, time.png). Needs gnuplot.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
noise=${2:-0.5}
exe=$build/bin/softservo
[[ -x $exe ]] || { echo "error: $exe not found (build first: scripts/build.sh)" >&2; exit 2; }
out=runs/estimators
fig=docs/figures/estimators
mkdir -p "$out/configs" "$fig"
pipelines=("${@:3}")
[[ ${#pipelines[@]} -gt 0 ]] || pipelines=(configs/sim_point_2dof.toml configs/paper/fig08_b2.toml
                                           configs/paper/fig11a.toml configs/paper/fig15a.toml)
estimators=(broyden rls sliding_window ensemble sim.oracle)

# one pipeline file per (pipeline, estimator), next to the original's name
for p in "${pipelines[@]}"; do
  for e in "${estimators[@]}"; do
    python3 - "$p" "$e" "$out/configs/$(basename "$p" .toml)--$e.toml" <<'PY'
import re, sys
src, est, dst = sys.argv[1:]
out, table = [], None
for line in open(src):
    m = re.match(r"\s*\[\[?([^\]]+)\]\]?", line)
    if m:
        table = m.group(1).strip()
    if table == "estimator":
        if re.match(r"\s*plugin\s*=", line):
            line = f'plugin = "{est}"\n'
        elif est == "sim.oracle" and re.match(r"\s*[A-Za-z_]+\s*=", line):
            continue
        elif re.match(r"\s*(gain|max_correction)\s*=", line) and est not in ("broyden", "ensemble"):
            continue
    out.append(line)
open(dst, "w").write("".join(out))
PY
  done
done

jobs=()
for p in "${pipelines[@]}"; do for e in "${estimators[@]}"; do
  c=$out/configs/$(basename "$p" .toml)--$e.toml
  n=$(basename "$c" .toml)
  jobs+=("$c $out/$n" "$c $out/$n--noisy --set world.camera.noise_px=$noise")
done; done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 sh -c \
  'o=$1; shift; "'"$exe"'" run "$0" --quiet --force --out "$o" "$@" >/dev/null 2>"$o.stderr"; echo "$(basename "$o"): exit $?"'

python3 - "$out" "$fig" "$noise" "${pipelines[@]}" <<'PY'
import json, os, sys
out, fig, noise = sys.argv[1], sys.argv[2], sys.argv[3]
names = [os.path.basename(p)[:-5] for p in sys.argv[4:]]
ests = ["broyden", "rls", "sliding_window", "ensemble", "sim.oracle"]
def cell(run):
    try:
        s = json.load(open(os.path.join(out, run, "summary.json")))
    except OSError:
        return None
    return s
rows = ["| pipeline | noise px | " + " | ".join(ests) + " |", "|---|---|" + "---|" * len(ests)]
dat = []
for n in names:
    for tag, px in (("", "0"), ("--noisy", noise)):
        cells, times = [], []
        for e in ests:
            s = cell(f"{n}--{e}{tag}")
            if s is None:
                cells.append("no run"); times.append("NaN"); continue
            if s.get("converged"):
                cells.append(f"{s['converge_time_s']:.2f} s (start-up {s['init_time_s']:.2f} s)")
                times.append(f"{s['converge_time_s']:.3f}")
            else:
                cells.append(f"not converged ({s.get('stop_reason', '?')}, ‖Δη‖ {s.get('final_error_norm', float('nan')):.2f})")
                times.append("NaN")
        rows.append(f"| {n} | {px} | " + " | ".join(cells) + " |")
        dat.append(f'"{n}{" " + px + " px" if tag else ""}" ' + " ".join(times))
open(os.path.join(fig, "table.md"), "w").write("\n".join(rows) + "\n")
open(os.path.join(fig, "time.dat"), "w").write("\n".join(dat) + "\n")
PY
gnuplot <<EOF2
set terminal pngcairo size 1000,520 font ",10" noenhanced
set output "$fig/time.png"
set title "Time to converge (s) per estimator; no bar = did not converge"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set ylabel "time to converge (s)"
set xtics rotate by -30
set key top left
set yrange [0:*]
plot "$fig/time.dat" using 2:xtic(1) title "broyden", '' using 3 title "rls", '' using 4 title "sliding_window", '' using 5 title "ensemble", '' using 6 title "sim.oracle (exact Â)"
EOF2
cat "$fig/table.md"
