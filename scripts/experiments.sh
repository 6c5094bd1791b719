#!/usr/bin/env bash
# Re-runs every experiment of the paper (configs/paper, Section V) in
# simulation and regenerates docs/experiments.md and its figures:
#
#   scripts/experiments.sh [BUILD_DIR]        (default: build)
#
# 1. identifies the LS model of fig08_ls (softservo identify) into
#    configs/paper/fig08_ls.params.toml (deterministic: the same file again);
# 2. runs every pipeline, two at a time, into runs/paper/<name>, and fig08_ls
#    once more with a model identified over a narrow box (±5, ±4 mm);
# 3. makes the figures and tables with `softservo report`, one report per
#    figure of the paper, into docs/figures/<figure>/ (PNGs and report.md);
# 4. with SOFTSERVO_ROBUSTNESS=1 (long: a few hundred simulated cases), runs
#    the robustness study configs/studies/robustness.toml with `softservo
#    sweep` into runs/robustness (resumable: an interrupted run continues) and
#    copies its summary and figures into docs/figures/robustness/;
#    The shape tasks (configs/shape) run too and get one report, "shape"
#    (each narrow-LS variant X_ls.toml identified first), plus the
#    Broyden-against-LS table and figures of scripts/shape-ls-figures.sh,
#    and the contour tasks' outline figures (scripts/contour-figures.sh).
# 5. writes docs/experiments.md: the narrative below, then each report, then
#    the robustness study's summary when docs/figures/robustness/ has one.
# With SOFTSERVO_PAPER=0 the paper's runs and reports (steps 1-3 for
# configs/paper) are skipped and their committed reports reused: only the
# shape tasks run again (a few minutes instead of the whole set).
# Needs a build of softservo and the plugins, and gnuplot.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exe=$build/bin/softservo
[[ -x $exe ]] || { echo "error: $exe not found (build first: scripts/build.sh)" >&2; exit 2; }
runs=runs/paper
mkdir -p "$runs"

paper=${SOFTSERVO_PAPER:-1}
if [[ $paper == 1 ]]; then
  echo "== identify (fig08_ls)"
  "$exe" identify configs/paper/fig08_ls.toml --out configs/paper/fig08_ls.params.toml

  names=(fig08_ls fig08_b1 fig08_b2 fig10_b2 fig10_hw1 fig10_hw2 fig11a fig11b fig15a fig15b)
  echo "== runs"
  printf '%s\n' "${names[@]}" | xargs -P 2 -I{} sh -c \
    '"$1" run "configs/paper/$3.toml" --quiet --force --out "$2/$3"' _ "$exe" "$runs" {}
fi

echo "== shape tasks (configs/shape): identify each narrow-LS variant, then run every task"
for ls in configs/shape/*_ls.toml; do
  "$exe" identify "$ls" --out "${ls%.toml}.params.toml"
done
shapes=()
for f in configs/shape/*.toml; do [[ $f == *.params.toml ]] || shapes+=("$(basename "$f" .toml)"); done
# (the narrow-LS variants are meant to fail: their non-zero exit is reported, not fatal)
printf '%s\n' "${shapes[@]}" | xargs -P 2 -I{} sh -c \
  '"$1" run "configs/shape/$3.toml" --quiet --force --out "$2/$3" || echo "$3: exit status $? (did not converge)"' _ "$exe" "$runs" {}

if [[ $paper == 1 ]]; then
  echo "== LS identified over a narrow box (a quarter of the way to the target)"
  "$exe" identify configs/paper/fig08_ls.toml --set 'estimator.identify_amplitude=[0.005, 0.004]' \
    --out "$runs/fig08_ls_narrow.params.toml"
  "$exe" run configs/paper/fig08_ls.toml --quiet --force --out "$runs/fig08_ls_narrow" \
    --set "estimator.file=\"$PWD/$runs/fig08_ls_narrow.params.toml\""
fi

echo "== reports"
report() {  # report FIGURE RUN...
  local fig=$1
  shift
  local dirs=()
  for r in "$@"; do dirs+=("$runs/$r"); done
  local tmp=$runs/report-$fig
  "$exe" report "${dirs[@]}" --force --out "$tmp" >/dev/null
  rm -rf "docs/figures/$fig"
  mkdir -p "docs/figures/$fig"
  cp "$tmp"/*.png "docs/figures/$fig/"
  # images relative to docs/, headings one level down
  sed -e "s#](\([^)]*\.png\))#](figures/$fig/\1)#" -e 's/^## /#### /' -e '/^# softservo report/d' \
    "$tmp/report.md" > "docs/figures/$fig/report.md"
}
if [[ $paper == 1 ]]; then
  report fig08 fig08_ls fig08_ls_narrow fig08_b1 fig08_b2
  report fig10 fig10_b2 fig10_hw1 fig10_hw2
  report fig11a fig11a
  report fig11b fig11b
  report fig15a fig15a
  report fig15b fig15b
fi
report shape "${shapes[@]}"
scripts/shape-ls-figures.sh "$runs" > docs/figures/shape/ls_contrast.md
# the contour tasks' start and end outlines over the camera image (reruns
# each contour task with --record, and its target's probe)
scripts/contour-figures.sh "$build" "$runs/contour"

if [[ ${SOFTSERVO_ROBUSTNESS:-0} == 1 ]]; then
  echo "== robustness study (configs/studies/robustness.toml)"
  "$exe" sweep configs/studies/robustness.toml --out runs/robustness
  rm -rf docs/figures/robustness
  mkdir -p docs/figures/robustness
  cp runs/robustness/*.png docs/figures/robustness/
  # images relative to docs/, headings one level down, commands relative to the repository
  sed -e "s#](\([^)]*\.png\))#](figures/robustness/\1)#" -e 's/^## /#### /' \
    -e 's/^# Study: .*/### Generated tables and figures/' -e "s#$PWD/##g" \
    runs/robustness/summary.md > docs/figures/robustness/summary.md
fi

echo "== docs/experiments.md"
section() { cat "docs/figures/$1/report.md"; }
{
  sed -n '/^<!-- narrative: intro -->$/,/^<!-- end -->$/p' docs/experiments.in.md | sed '1d;$d'
  for fig in fig08 fig10 fig11a fig11b fig15a fig15b; do
    sed -n "/^<!-- narrative: $fig -->\$/,/^<!-- end -->\$/p" docs/experiments.in.md | sed '1d;$d'
    echo
    echo "### Generated tables and figures"
    echo
    section "$fig"
  done
  if [[ -f docs/figures/robustness/summary.md ]]; then
    sed -n '/^<!-- narrative: robustness -->$/,/^<!-- end -->$/p' docs/experiments.in.md | sed '1d;$d'
    echo
    cat docs/figures/robustness/summary.md
  fi
  # the estimator comparison (scripts/compare-estimators.sh makes its table)
  sed -n '/^<!-- narrative: estimators -->$/,/^<!-- end -->$/p' docs/experiments.in.md | sed '1d;$d'
  if [[ -f docs/figures/estimators/table.md ]]; then
    echo
    cat docs/figures/estimators/table.md
    echo
    echo '![time to converge per estimator](figures/estimators/time.png)'
    echo
  fi
  sed -n '/^<!-- narrative: shape -->$/,/^<!-- end -->$/p' docs/experiments.in.md | sed '1d;$d'
  echo
  cat docs/figures/shape/ls_contrast.md
  echo
  for png in docs/figures/shape/*_ls_contrast.png; do
    echo "![$(basename "$png" .png)](figures/shape/$(basename "$png"))"
    echo
  done
  echo "### Generated tables and figures"
  echo
  section shape
  sed -n '/^<!-- narrative: contour -->$/,/^<!-- end -->$/p' docs/experiments.in.md | sed '1d;$d'
  sed -n '/^<!-- narrative: outro -->$/,/^<!-- end -->$/p' docs/experiments.in.md | sed '1d;$d'
} > docs/experiments.md
echo "wrote docs/experiments.md"
