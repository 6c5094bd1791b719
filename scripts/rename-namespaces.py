#!/usr/bin/env python3
"""Moves the code under an older namespace name to the scheme of
docs/architecture.md section 8, in one pass over the tracked C++ files:

    sim                        -> softservo::sim
    softservo::simnode         -> softservo::sim_node
    softservo::rt              -> softservo::host::rt
    softservo::run             -> softservo::host
    softservo::ros_plugins     -> softservo::ros   (roscpp's own written ::ros)
    softservo::ros2_plugins    -> softservo::ros2
    softservo::settings_detail -> softservo::detail

Run it from anywhere in the checkout: `scripts/rename-namespaces.py`. It
rewrites the files in place, then formats the ones it changed with
clang-format (a qualified name is longer; --no-format skips that), and
prints what it changed. Running it again changes nothing: every rule
matches the old spelling only.
"""
import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

CPP_SUFFIXES = {".cpp", ".hpp", ".h", ".cc", ".hh", ".cxx", ".ipp"}

# Not preceded by a name character or a scope operator: a bare name, not a
# part of a longer name or of a qualified one.
BARE = r"(?<![\w:])"


def opens_host(text):
    """The file has code inside softservo::host, where `rt::` finds
    softservo::host::rt and softservo::host's own names need no qualifier."""
    return re.search(r"\bnamespace\s+softservo::host\b(?!::)", text) is not None


def rename(text):
    # ROS 1 first, while every bare `ros::` still means roscpp's namespace:
    # once softservo::ros exists, a bare `ros::` inside softservo (or next to
    # `using namespace softservo::ros`) would find it instead.
    text = re.sub(BARE + r"ros::", "::ros::", text)

    # The two ROS plugin families, named as their folders.
    for old, new in (("ros_plugins", "ros"), ("ros2_plugins", "ros2")):
        text = re.sub(r"\bsoftservo::" + old + r"\b", "softservo::" + new, text)
        text = re.sub(BARE + old + r"::", "softservo::" + new + "::", text)

    # The sim node tools: softservo::sim_node.
    text = re.sub(r"\bsimnode\b", "sim_node", text)

    # The SDK's settings internals join its other internals.
    text = re.sub(r"\bsettings_detail\b", "detail", text)

    # The realtime helpers and the run helpers are the host's.
    in_host = opens_host(text)
    text = re.sub(r"\bsoftservo::rt\b", "softservo::host::rt", text)
    text = re.sub(r"\bsoftservo::run::", "softservo::host::", text)
    text = re.sub(r"\bnamespace softservo::run\b(?!_)", "namespace softservo::host", text)
    if not re.search(r"\bnamespace\s+rt\s*=", text):  # a file's own alias named rt stays
        if not in_host:
            text = re.sub(BARE + r"rt::", "softservo::host::rt::", text)
    text = re.sub(BARE + r"run::", "" if in_host else "softservo::host::", text)

    # The simulator's global `sim` becomes softservo::sim: its namespace
    # blocks (and their closing comments, and `using namespace sim`), then
    # every bare `sim::` qualification (also valid inside softservo).
    text = re.sub(BARE + r"namespace sim\b", "namespace softservo::sim", text)
    text = re.sub(r"(?<![\w:.])sim::", "softservo::sim::", text)
    return text


# The layout section's note on the older names, once they are gone.
DOC = "docs/architecture.md"
DOC_OLD = re.compile(
    r"Code under an older name \(`sim`, `softservo::ros_plugins`,\s*"
    r"`softservo::ros2_plugins`, `softservo::rt`, `softservo::run`,\s*"
    r"`softservo::simnode`, `softservo::settings_detail`\) moves to this scheme in\s*"
    r"one scripted rename, done when no other branch is open on those files\."
)
DOC_NEW = (
    "The older names (`sim`, `softservo::ros_plugins`,\n"
    "`softservo::ros2_plugins`, `softservo::rt`, `softservo::run`,\n"
    "`softservo::simnode`, `softservo::settings_detail`) were moved to this\n"
    "scheme by `scripts/rename-namespaces.py`; a branch that still uses them\n"
    "can run it again."
)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-format", action="store_true", help="do not run clang-format on the changed files")
    args = ap.parse_args()
    root = Path(
        subprocess.run(["git", "rev-parse", "--show-toplevel"], check=True, capture_output=True, text=True).stdout.strip()
    )
    files = subprocess.run(["git", "ls-files", "-z"], cwd=root, check=True, capture_output=True, text=True).stdout
    changed = []
    for name in filter(None, files.split("\0")):
        path = root / name
        if path.suffix not in CPP_SUFFIXES or not path.is_file() or path.is_symlink():
            continue
        old = path.read_text(encoding="utf-8")
        new = rename(old)
        if new != old:
            path.write_text(new, encoding="utf-8")
            changed.append(name)
    doc = root / DOC
    if doc.is_file():
        old = doc.read_text(encoding="utf-8")
        new = DOC_OLD.sub(DOC_NEW, old)
        if new != old:
            doc.write_text(new, encoding="utf-8")
            print("rewrote the namespace note of", DOC)
    if changed and not args.no_format:
        clang_format = shutil.which("clang-format")
        if clang_format is None:
            print("warning: clang-format not found: the changed files are not formatted", file=sys.stderr)
        else:
            subprocess.run([clang_format, "-i", *changed], cwd=root, check=True)
    for name in changed:
        print("renamed in", name)
    print(f"{len(changed)} file(s) changed")


if __name__ == "__main__":
    main()
