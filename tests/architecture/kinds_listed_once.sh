#!/bin/sh
# kinds_listed_once.sh [--skip DIR] KINDS_HPP PATH...
#
# The kinds table (softservo/kinds.hpp) is the only list of the component
# kinds. Fails, one line per offence, when a source file under PATH (a file
# or a directory, searched for C++, CMake, shell and Python files) names
# three or more kinds on neighbouring lines: a list, an if-chain or a switch
# of its own, which a new row would silently miss. A kind is named by its
# quoted name or table ("camera", "features"), its enumerator (Kind::Camera)
# or, in shell and CMake code, the bare word (for kind in camera tracker ...).
# Comments are skipped. Mentions one or more lines apart are separate uses
# (a test asking for a feature, then for a robot), not a list; but three
# kinds as `case Kind::X` or `return Kind::X` anywhere in one file are a
# switch or a mapping of the kinds, however far apart.
#
# What a consumer does per kind it writes as one overload per interface,
# f(KindTag<Camera>), reached through for_each_kind / visit_kind. --skip
# leaves out a directory (the fixtures that prove the check finds lists).
set -eu
skip=
if [ "${1:-}" = --skip ]; then
  skip=$2
  shift 2
fi
[ $# -ge 2 ] || { echo "usage: kinds_listed_once.sh [--skip DIR] KINDS_HPP PATH..." >&2; exit 2; }
table=$1
shift
[ -f "$table" ] || { echo "kinds_listed_once: $table not found" >&2; exit 2; }
list=$(mktemp)
trap 'rm -f "$list"' EXIT
find "$@" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' -o -name '*.in' \
  -o -name '*.cmake' -o -name 'CMakeLists.txt' -o -name '*.sh' -o -name '*.py' \) |
  { if [ -n "$skip" ]; then grep -v -F "$skip/"; else cat; fi; } | sort >"$list"
[ -s "$list" ] || { echo "kinds_listed_once: no source files under $*" >&2; exit 2; }

# The rows: TypedKindRow<Interface>{{Kind::Enumerator, "name", "table", ...
awk -v table="$table" -v listfile="$list" '
BEGIN {
  n = 0
  while ((getline line < table) > 0) {
    if (match(line, /TypedKindRow<[A-Za-z]+> *\{\{Kind::[A-Za-z]+, *"[a-z_.]+", *"[a-z_.]+"/)) {
      row = substr(line, RSTART, RLENGTH)
      gsub(/[{}<>",]/, " ", row)
      split(row, f, " ")  # TypedKindRow Interface Kind::Enumerator name table
      sub(/^Kind::/, "", f[3])
      enumerator[n] = f[3]; name[n] = f[4]; tab[n] = f[5]; n++
    }
  }
  close(table)
  if (n < 2) { print "kinds_listed_once: found " n " rows in " table "; has its layout changed?"; exit 2 }
  offences = 0; files = 0
  while ((getline file < listfile) > 0) {
    if (file == table) continue
    files++
    shell = file ~ /(\.sh|\.cmake|CMakeLists\.txt|\.py)$/
    last = -10; start = 0; reported = 0; delete seen; count = 0; lineno = 0
    delete dispatch; dispatched = 0; dispatch_start = 0
    while ((getline line < file) > 0) {
      lineno++
      if (shell) sub(/#.*/, "", line); else sub(/\/\/.*/, "", line)
      found = 0
      for (k = 0; k < n; k++)
        if (!(k in dispatch) && match(line, "(case|return)[ \t]+Kind::" enumerator[k] "([^A-Za-z0-9_]|$)")) {
          dispatch[k] = 1
          if (++dispatched == 1) dispatch_start = lineno
          if (dispatched == 3) {
            print file ":" dispatch_start ": switches over or maps to the kinds (case/return Kind::...); read softservo/kinds.hpp instead (for_each_kind, visit_kind, KindTag overloads)"
            offences++
          }
        }
      for (k = 0; k < n; k++) {
        hit = index(line, "\"" name[k] "\"") || index(line, "\"" tab[k] "\"") ||
              match(line, "Kind::" enumerator[k] "([^A-Za-z0-9_]|$)")
        if (!hit && shell)
          hit = match(line, "(^|[^A-Za-z0-9_.\\[\"])(" name[k] "|" tab[k] ")([^A-Za-z0-9_\\]\"]|$)")
        if (!hit) continue
        if (!found && lineno - last > 1) { delete seen; count = 0; start = lineno; reported = 0 }
        found = 1
        if (!(k in seen)) { seen[k] = 1; count++ }
      }
      if (!found) continue
      last = lineno
      if (count >= 3 && !reported) {
        names = ""
        for (k = 0; k < n; k++) if (k in seen) names = names (names == "" ? "" : ", ") name[k]
        print file ":" start ": names the kinds " names " as a list of its own; read softservo/kinds.hpp instead (for_each_kind, visit_kind, KindTag overloads)"
        reported = 1; offences++
      }
    }
    close(file)
  }
  close(listfile)
  if (offences) { print offences " place(s) list the kinds besides " table; exit 1 }
  print "kinds_listed_once: " files " files name no list of kinds besides " table " (" n " rows)"
  exit 0
}' </dev/null
