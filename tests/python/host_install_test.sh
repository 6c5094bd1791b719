#!/bin/sh
# The host as others use it from an installed prefix: a C++ program built
# with find_package(softservo) against softservo::host runs a pipeline; the
# installed Python package runs one too and finds its plugins; the bash
# completion loads and completes; the man page renders.
#
# usage: host_install_test.sh BUILD_DIR SOURCE_DIR   (CMAKE, CMAKE_GENERATOR, PYTHON from the environment)
set -eu
BUILD=$1
SRC=$2
CMAKE=${CMAKE:-cmake}
GEN=${CMAKE_GENERATOR:-Ninja}
PYTHON=${PYTHON:-python3}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
P=$WORK/prefix
step() { echo "== $*"; }
fail() { echo "FAILED: $*"; exit 1; }
export XDG_CACHE_HOME="$WORK/cache"

step "install into a fresh prefix"
"$CMAKE" --install "$BUILD" --prefix "$P" >"$WORK/install.log" || { cat "$WORK/install.log"; fail "cmake --install"; }
for f in include/softservo/host.hpp lib/libsoftservo-host.so share/man/man1/softservo.1 \
         share/bash-completion/completions/softservo lib/python3/dist-packages/softservo/__init__.py; do
  [ -e "$P/$f" ] || fail "$f not installed"
done

step "a C++ program against softservo::host, found with find_package"
"$CMAKE" -S "$SRC/tests/python/embed" -B "$WORK/embed" -G "$GEN" -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$WORK/configure.log" 2>&1 || { cat "$WORK/configure.log"; fail "configure"; }
"$CMAKE" --build "$WORK/embed" >"$WORK/build.log" 2>&1 || { cat "$WORK/build.log"; fail "build"; }
host=$(readlink -f "$(ldd "$WORK/embed/embed_softservo" | awk '/libsoftservo-host/ {print $3}')")
case "$host" in "$(readlink -f "$P")"/lib/*) ;; *) fail "the program resolves libsoftservo-host to '$host'";; esac
"$WORK/embed/embed_softservo" "$SRC/configs/linear_point_2dof.toml" "$WORK/embed-run" || fail "the embedded run"
grep -q '"converged": *true' "$WORK/embed-run/summary.json" || fail "the embedded run's summary.json"

step "the installed Python package"
PYTHONPATH="$P/lib/python3/dist-packages" "$PYTHON" -c "
import softservo, sys
assert softservo.__file__.startswith(sys.argv[1]), softservo.__file__
assert softservo.program() == sys.argv[1] + '/bin/softservo', softservo.program()
run = softservo.run(sys.argv[2])
assert run.converged, run.stop_reason
print('python:', run)
" "$(readlink -f "$P")" "$SRC/configs/linear_point_2dof.toml" || fail "the installed package"

step "bash completion"
bash -c ". /usr/share/bash-completion/bash_completion; . '$P/share/bash-completion/completions/softservo'; complete -p softservo" \
  | grep -q -- '-F _softservo softservo' || fail "complete -p softservo"
words=$(PATH="$P/bin:$PATH" bash -c ". /usr/share/bash-completion/bash_completion
. '$P/share/bash-completion/completions/softservo'
complete_words() { COMP_WORDS=(\"\$@\"); COMP_CWORD=\$((\$# - 1)); COMP_LINE=\"\$*\"; COMP_POINT=\${#COMP_LINE}; _softservo; echo \"\${COMPREPLY[*]}\"; }
complete_words softservo va
complete_words softservo inspect broy
complete_words softservo run x.toml --cl
complete_words softservo run x.toml --clock w")
echo "$words"
echo "$words" | sed -n 1p | grep -qx validate || fail "commands"
echo "$words" | sed -n 2p | grep -qx broyden || fail "plugin names"
echo "$words" | sed -n 3p | grep -qx -- --clock || fail "options"
echo "$words" | sed -n 4p | grep -qx wall || fail "option values"

step "man page"
MANWIDTH=80 man -l "$P/share/man/man1/softservo.1" >"$WORK/man.txt" 2>&1 || { cat "$WORK/man.txt"; fail "man -l"; }
grep -q "Command inspect" "$WORK/man.txt" || { head -40 "$WORK/man.txt"; fail "the page lacks the commands"; }
echo "host install test: ok"
