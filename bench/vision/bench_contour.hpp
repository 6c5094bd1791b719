// The `contour` tracker's cost per frame at 640 × 480 on rendered footage of
// the simulator's sponge (closed outline) and foam beam (centre line) in
// front of the plain backdrop, with the grippers in view; printed by
// bench_vision_tracking after the Lucas–Kanade table.
#pragma once

// Prints one row per configuration; `lk_default_us` is lucas_kanade's cost
// per frame (default configuration) at k = 20 points, for the ratio column.
void print_contour_costs(double lk_default_us);
