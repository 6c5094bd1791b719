#!/usr/bin/env bash
# The real `run --pick` window, under a virtual X server: xdotool clicks near
# the dots of the first frame (one wrong click, undone with the right
# button), presses Enter, and the vision task must start from the dots and
# converge, watched live in the --display window (both windows are
# media.display's, on one GUI thread: the pick's before the run, the
# display's during it). Where the dots are comes from a run without --pick
# (the tracker's own detection), so nothing here hard-codes pixels.
# The picked run keeps the wall clock, so that its display window stays up
# long enough (5 s, not 0.3) for xdotool to see it.
#   pick_window_test.sh HOST CONFIG OUT_DIR     (run inside xvfb-run)
set -euo pipefail
host=$1 config=$2 out=$3
rm -rf "$out"
mkdir -p "$out"

# s0..s9 of the first log row of a run: the tracker's initial points.
first_points() { awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i } NR == 2 {
  for (j = 0; j < 10; ++j) printf "%s ", $col["s" j]; print "" }' "$1/log.csv"; }

"$host" run "$config" --out "$out/auto" --quiet --set task.duration=0.1 > /dev/null || true
read -r -a dots <<< "$(first_points "$out/auto")"
[ "${#dots[@]}" -eq 10 ] || { echo "no reference points"; exit 1; }

"$host" run "$config" --pick --display --clock wall --out "$out/picked" > "$out/picked.txt" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
win=$(timeout 60 xdotool search --sync --name "pick the initial points" | head -1)
sleep 1  # the first image is drawn
click() { xdotool mousemove --window "$win" "$1" "$2" click "$3"; sleep 0.3; }
offsets=(2 -1 -2 2 1 -2 -1 1 2 2)  # a person's aim, px
click 400 420 1  # a mistake...
click 400 420 3  # ...undone
for i in 0 1 2 3 4; do
  click "$(awk -v a="${dots[2*i]}" -v b="${offsets[2*i]}" 'BEGIN { printf "%.0f", a + b }')" \
        "$(awk -v a="${dots[2*i+1]}" -v b="${offsets[2*i+1]}" 'BEGIN { printf "%.0f", a + b }')" 1
done
xdotool key --window "$win" Return
timeout 60 xdotool search --sync --name '^softservo$' > /dev/null || { echo "no --display window"; exit 1; }
rc=0
timeout 120 tail --pid=$pid -f /dev/null || { echo "the run did not end"; exit 1; }
wait $pid || rc=$?
cat "$out/picked.txt"
[ "$rc" -eq 0 ] || { echo "run --pick exited $rc"; exit 1; }
grep -q "picked: --set 'tracker.initial_points=" "$out/picked.txt"
grep -q '^initial_points = \[' "$out/picked/config.toml"
read -r -a got <<< "$(first_points "$out/picked")"
for j in $(seq 0 9); do
  awk -v a="${got[j]}" -v b="${dots[j]}" -v j="$j" \
    'BEGIN { d = a - b; if (d < -0.3 || d > 0.3) { print "s" j " starts " d " px from the dot"; exit 1 } }'
done
echo "started on the dots (within 0.3 px) and converged"
