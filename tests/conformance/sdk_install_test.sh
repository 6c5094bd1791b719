#!/bin/sh
# The SDK as a third party sees it: install softservo into a fresh prefix,
# build sdk/examples/polygon_area against it with plain find_package, prove
# it with `softservo conformance` and its own ctest, run it in a pipeline
# that must converge (and in one with more feature values than robot axes:
# pipeline_two_axes.toml); build sdk/examples/socket_robot and pass its ctest
# against the installed reference peer, and see the same ctest without the
# peer fail (UNTESTED); then scaffold a feature with `softservo new-plugin`,
# build it the same way and see `softservo plugins` list it.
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
         share/softservo/examples/polygon_area/CMakeLists.txt share/softservo/examples/polygon_area/polygon_area.cpp \
         share/softservo/examples/socket_robot/socket_robot.cpp bin/softservo-robot-server \
         include/softservo/robot_protocol.hpp; do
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

step "the robot example against the installed reference peer"
"$CMAKE" -S "$P/share/softservo/examples/socket_robot" -B "$WORK/robot" -G "$GEN" -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$WORK/robot.log" \
  && "$CMAKE" --build "$WORK/robot" >>"$WORK/robot.log" || { cat "$WORK/robot.log"; fail "build the robot example"; }
# C++20 comes with softservo::sdk: the example sets no standard of its own.
grep -rqE -- '-std=(gnu|c)\+\+(20|2a)' "$WORK/robot/build.ninja" "$WORK/robot/CMakeFiles" 2>/dev/null \
  || fail "softservo::sdk does not carry C++20 to the plugin it builds"
"$CTEST" --test-dir "$WORK/robot" --output-on-failure >"$WORK/robot-ctest.log" \
  || { cat "$WORK/robot-ctest.log"; fail "socket_robot does not pass with its peer"; }
grep -q 'conformance.socket_robot .*Passed' "$WORK/robot-ctest.log" \
  || { cat "$WORK/robot-ctest.log"; fail "its conformance test did not run"; }
# The same ctest without the peer: every robot check skips, and it fails.
mkdir -p "$WORK/nopeer"
cat >"$WORK/nopeer/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.25)
project(nopeer LANGUAGES CXX)
find_package(softservo 0.1 REQUIRED)
softservo_add_plugin(socket_robot SOURCES $P/share/softservo/examples/socket_robot/socket_robot.cpp)
enable_testing()
softservo_add_conformance_test(socket_robot)
EOF
"$CMAKE" -S "$WORK/nopeer" -B "$WORK/nopeer/build" -G "$GEN" -DCMAKE_PREFIX_PATH="$P" >"$WORK/nopeer.log" \
  && "$CMAKE" --build "$WORK/nopeer/build" >>"$WORK/nopeer.log" || { cat "$WORK/nopeer.log"; fail "build without peer"; }
if "$CTEST" --test-dir "$WORK/nopeer/build" --output-on-failure >"$WORK/nopeer-ctest.log"; then
  cat "$WORK/nopeer-ctest.log"; fail "a conformance ctest whose every robot check skips passed"
fi
grep -q 'UNTESTED  socket_robot' "$WORK/nopeer-ctest.log" || { cat "$WORK/nopeer-ctest.log"; fail "no UNTESTED line"; }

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
