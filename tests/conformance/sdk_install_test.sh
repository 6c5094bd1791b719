#!/bin/sh
# The SDK as a third party sees it: install softservo into a fresh prefix,
# build sdk/examples/polygon_area against it with plain find_package, prove
# it with `softservo conformance` and its own ctest, run it in a pipeline
# that must converge (and in one with more feature values than robot axes:
# pipeline_two_axes.toml), then scaffold a feature with `softservo
# new-plugin`, build it the same way and see `softservo plugins` list it.
#
# usage: sdk_install_test.sh BUILD_DIR SOURCE_DIR   (CMAKE, CMAKE_GENERATOR from the environment)
set -eu
BUILD=$1
SRC=$2
CMAKE=${CMAKE:-cmake}
CTEST=$(dirname "$CMAKE")/ctest
[ -x "$CTEST" ] || CTEST=ctest
GEN=${CMAKE_GENERATOR:-Ninja}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
P=$WORK/prefix
step() { echo "== $*"; }
fail() { echo "FAILED: $*"; exit 1; }

step "install into a fresh prefix"
"$CMAKE" --install "$BUILD" --prefix "$P" >"$WORK/install.log" || { cat "$WORK/install.log"; fail "cmake --install"; }
for f in bin/softservo include/softservo/plugin.hpp lib/libsoftservo-sdk.so \
         lib/cmake/softservo/softservoConfig.cmake lib/cmake/softservo/softservoConfigVersion.cmake \
         lib/cmake/softservo/softservoTargets.cmake lib/cmake/softservo/softservoPlugin.cmake \
         lib/softservo/plugins/softservo_testworld.so share/doc/softservo/plugin-guide.md \
         share/doc/softservo/user-guide.md share/doc/softservo/README.md \
         share/softservo/examples/polygon_area/CMakeLists.txt share/softservo/examples/polygon_area/polygon_area.cpp; do
  [ -e "$P/$f" ] || fail "$f not installed"
done
# RPATHs: the host and every plugin resolve the SDK inside the prefix.
for bin in "$P/bin/softservo" "$P"/lib/softservo/plugins/*.so; do
  sdk=$(readlink -f "$(ldd "$bin" | awk '/libsoftservo-sdk/ {print $3}')")
  case "$sdk" in "$(readlink -f "$P")"/lib/*) ;; *) fail "$bin resolves libsoftservo-sdk to '$sdk', not inside the prefix";; esac
done
"$P/bin/softservo" plugins >"$WORK/plugins.txt" || { cat "$WORK/plugins.txt"; fail "installed host cannot list its plugins"; }
grep -q '^robot  *mock' "$WORK/plugins.txt" || fail "installed host does not find the installed plugins"

step "build the installed example against the prefix only"
"$CMAKE" -S "$P/share/softservo/examples/polygon_area" -B "$WORK/example" -G "$GEN" -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$WORK/configure.log" || { cat "$WORK/configure.log"; fail "configure example"; }
"$CMAKE" --build "$WORK/example" >"$WORK/build.log" || { cat "$WORK/build.log"; fail "build example"; }

step "conformance of the example"
"$P/bin/softservo" conformance "$WORK/example/polygon_area.so" || fail "polygon_area does not pass conformance"
"$CTEST" --test-dir "$WORK/example" --output-on-failure >"$WORK/ctest.log" || { cat "$WORK/ctest.log"; fail "the example's own conformance test"; }
grep -q 'conformance.polygon_area .*Passed' "$WORK/ctest.log" || { cat "$WORK/ctest.log"; fail "softservo_add_conformance_test did not run"; }

step "the example in a pipeline"
"$P/bin/softservo" --plugin-path "$WORK/example" run "$P/share/softservo/examples/polygon_area/pipeline.toml" \
  --out "$WORK/run" --quiet || fail "the polygon_area pipeline did not converge"
grep -q '"converged": *true' "$WORK/run/summary.json" || fail "summary.json does not say converged"
cat "$WORK/run/summary.json" | head -c 400; echo

step "the example with more feature values than robot axes (m = 3, n = 2)"
"$P/bin/softservo" --plugin-path "$WORK/example" run "$P/share/softservo/examples/polygon_area/pipeline_two_axes.toml" \
  --out "$WORK/run2" --quiet || fail "the polygon_area pipeline on two axes did not converge"
grep -q '"converged": *true' "$WORK/run2/summary.json" || fail "summary.json (two axes) does not say converged"
grep -q '"m": *3' "$WORK/run2/summary.json" && grep -q '"n": *2' "$WORK/run2/summary.json" \
  || fail "summary.json (two axes) does not say m = 3, n = 2"

step "new-plugin feature myfeat"
"$P/bin/softservo" new-plugin feature myfeat "$WORK/myfeat" || fail "new-plugin"
"$CMAKE" -S "$WORK/myfeat" -B "$WORK/myfeat/build" -G "$GEN" -DCMAKE_PREFIX_PATH="$P" >"$WORK/myfeat.log" \
  && "$CMAKE" --build "$WORK/myfeat/build" >>"$WORK/myfeat.log" || { cat "$WORK/myfeat.log"; fail "build the skeleton"; }
"$P/bin/softservo" --plugin-path "$WORK/myfeat/build" plugins | grep -q '^feature  *myfeat ' \
  || fail "softservo plugins --plugin-path does not list myfeat"
SOFTSERVO_PLUGIN_PATH="$WORK/myfeat/build" "$P/bin/softservo" plugins | grep -q '^feature  *myfeat ' \
  || fail "SOFTSERVO_PLUGIN_PATH does not find myfeat"
"$P/bin/softservo" conformance "$WORK/myfeat/build/myfeat.so" >"$WORK/myfeat-conformance.txt" \
  || { cat "$WORK/myfeat-conformance.txt"; fail "the skeleton does not pass conformance"; }
echo "sdk install test: ok"
