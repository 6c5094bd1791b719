#!/usr/bin/env bash
# Checks a study of noisy variants against their noise-free case (the
# noise issue's check): every case converged, and each noisy case ended
# within 1 mm (0.02 rad for an angle coordinate) of the noise-free case of
# its group, compared on the robots' final pose x (the last row of log.csv).
#
#   softservo sweep configs/studies/noise.toml --out runs/noise
#   scripts/noise-check.sh runs/noise
#
# Prints one line per case and exits 1 when any check fails.
set -euo pipefail
dir=${1:?usage: scripts/noise-check.sh STUDY_OUT_DIR}
results=$dir/results.csv
[[ -f $results ]] || { echo "error: $results not found (run the study first)" >&2; exit 2; }

# The last row of a case's log as "x0 x1 ...", and the x units of its summary.
final_x() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /^x[0-9]+$/) col[++n] = i; next }
           { last = $0 } END { split(last, v, ","); for (i = 1; i <= n; ++i) printf "%s ", v[col[i]]; print "" }' \
    "$dir/cases/$1/log.csv"
}
x_units() {  # "m m rad": the x_units array of summary.json, one word per coordinate
  tr -d '\n ' < "$dir/cases/$1/summary.json" | sed -n 's/.*"x_units":\[\([^]]*\)\].*/\1/p' | tr ',' ' ' | tr -d '"'
}

fail=0
# id, group, noise, converged, stop_reason by header name
while IFS=$'\t' read -r id group noise converged reason; do
  base=$(awk -F, -v g="$group" 'NR == 1 { for (i = 1; i <= NF; ++i) h[$i] = i; next }
         $h["group"] == g && ($h["world.camera.noise_px"] + 0) == 0 { print $h["id"]; exit }' "$results")
  line="$group noise $noise: $reason"
  [[ $converged == true ]] || { echo "FAIL $line"; fail=1; continue; }
  if [[ -z $base || $base == "$id" ]]; then echo "ok   $line (the noise-free reference)"; continue; fi
  read -r -a x <<< "$(final_x "$id")"
  read -r -a x0 <<< "$(final_x "$base")"
  read -r -a units <<< "$(x_units "$id") "
  worst=""
  for i in "${!x[@]}"; do
    tol=0.001
    [[ ${units[$i]:-} == rad ]] && tol=0.02
    worst+=$(awk -v a="${x[$i]}" -v b="${x0[$i]}" -v t="$tol" -v u="${units[$i]:-}" \
      'BEGIN { d = a - b; if (d < 0) d = -d; printf "%s%.4g %s", (d > t ? "!" : ""), d, u }')" "
  done
  if [[ $worst == *'!'* ]]; then echo "FAIL $line, |x - x(noise-free)| = $worst"; fail=1
  else echo "ok   $line, |x - x(noise-free)| = $worst"; fi
done < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) h[$i] = i; next }
                  { print $h["id"] "\t" $h["group"] "\t" $h["world.camera.noise_px"] "\t" $h["converged"] "\t" $h["stop_reason"] }' \
         "$results")
exit $fail
