#!/usr/bin/env bash
# Finds a physically reachable target η* for an experiment (the same as
# `softservo find-target CONFIG V T`): deforms the
# simulated object to a known configuration x* = x(0) + v·T with a fixed
# velocity command v held for T seconds, and prints the features measured
# there (by the experiment's own camera, tracker and features).
#
#   scripts/find_target.sh CONFIG "[vx, vy, ...]" T [BUILD_DIR] [--set KEY=VALUE ...]
#
# The fixed command is the broyden estimator's initialisation phase with a
# constant v_slow (explore = "slow_motion", explore_frequency = 0) that never
# hands over (small_error tiny, explore_hold longer than the run, explore_timeout = T) and a run that stops at
# T; so CONFIG must use [estimator] plugin = "broyden" (its Â is not used:
# the condition guard is lifted for the probe). The camera renders
# every cycle (fps = 1/period) so the last frame shows the last pose.
# Prints x(0), x(T) and η(T); copy η(T) into the features' `target`.
# With several [[robots]], v has one entry per coordinate of x, the robots'
# axes in the order of their tables (configs/shape/beam_two_grippers.toml).
# v has n entries (the robot coordinates) and η(T) has m (the feature
# values), m ≥ n: with more feature values than axes, η(T) is a target the
# robots can reach, which a hand-picked η* of m values generally is not.
# Further --set overrides go to the probe run as well (e.g. another material:
# tests/sim/test_shape_tasks.cpp probes through this script).
set -euo pipefail
if [[ $# -lt 3 ]]; then
  sed -n '2,22p' "$0"
  exit 2
fi
config=$1 v=$2 T=$3
shift 3
build=build
if [[ $# -gt 0 && $1 != --* ]]; then
  build=$1
  shift
fi
# The work is the host's `softservo find-target` (also in an installed
# prefix); this script keeps the build-tree spelling.
exec "$build/bin/softservo" find-target "$config" "$v" "$T" "$@"
