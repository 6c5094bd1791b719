#!/bin/sh
# Every kind `softservo new-plugin` offers builds against an installed
# softservo and passes conformance as written (so an author starts green).
#
# usage: scaffold_kinds_test.sh BUILD_DIR   (CMAKE, CMAKE_GENERATOR from the environment)
set -eu
BUILD=$1
CMAKE=${CMAKE:-cmake}
GEN=${CMAKE_GENERATOR:-Ninja}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
P=$WORK/prefix
"$CMAKE" --install "$BUILD" --prefix "$P" >"$WORK/install.log" || { cat "$WORK/install.log"; exit 1; }
# The kinds it offers, as its help lists them: KIND:{camera,tracker,...}.
kinds=$("$P/bin/softservo" new-plugin --help | sed -n 's/.*kind TEXT:{\([a-z_,]*\)}.*/\1/p' | tr ',' ' ')
[ -n "$kinds" ] || { echo "FAILED: no kinds found in \`softservo new-plugin --help\`"; exit 1; }
status=0
for kind in $kinds; do
  dir=$WORK/my_$kind
  "$P/bin/softservo" new-plugin "$kind" "my_$kind" "$dir" >/dev/null
  if ! { "$CMAKE" -S "$dir" -B "$dir/build" -G "$GEN" -DCMAKE_PREFIX_PATH="$P" && "$CMAKE" --build "$dir/build"; } \
      >"$dir/build.log" 2>&1; then
    cat "$dir/build.log"
    echo "FAILED: the $kind skeleton does not build"
    status=1
    continue
  fi
  if "$P/bin/softservo" conformance "$dir/build/my_$kind.so" >"$dir/conformance.txt"; then
    echo "ok: $kind skeleton builds and passes conformance ($(tail -1 "$dir/conformance.txt"))"
  else
    cat "$dir/conformance.txt"
    echo "FAILED: the $kind skeleton fails conformance"
    status=1
  fi
done
exit $status
