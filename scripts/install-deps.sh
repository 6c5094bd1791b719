#!/usr/bin/env bash
# Installs what softservo needs to build, test and plot, from Debian packages.
# Safe to run again: packages already present are skipped.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libopencv-dev libboost-dev libtomlplusplus-dev libfmt-dev
  doctest-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox
  clang-tidy clang-format  # scripts/check-tidy.sh, scripts/check-format.sh (the ctests tidy, format)
  xvfb xauth xdotool  # a virtual X server and clicks, for the test of the --pick window
  libxcb1-dev         # media.display tries the X connection itself: Qt aborts the process when it fails
  slurm-wlm munge     # a single-node Slurm on 127.0.0.1, for the test of a study as a job array
  clang-14 libclang-rt-14-dev  # libFuzzer and its sanitizer runtimes (scripts/fuzz.sh)
  # ROS 1 (plugins/ros, softservo-sim-node, the `ros` tests): the C++ client and the
  # message headers found by pkg-config, and only the tools the tests run: roscore
  # (python3-roslaunch, with rosmaster and rosout), rostopic, rosbag. Not ros-core-dev:
  # that metapackage pulls catkin, every message family and the rosinstall tooling.
  libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev
  libcv-bridge-dev libimage-transport-dev
  python3-roslaunch rosout python3-rostopic python3-rosbag
  libvisualization-msgs-dev  # ros.telemetry's MarkerArray (rviz) on ROS 1
  # ROS 2 over DDS (plugins/ros2, softservo-sim-node2, the `ros2` tests): Eclipse Cyclone DDS,
  # the DDS of rmw_cyclonedds_cpp (its C library and the IDL compiler idlc), and eProsima
  # Fast DDS, ROS 2's default DDS, with fastddsgen, for the test that a second vendor's
  # participant sees and drives the cell (cmake/Ros2.cmake).
  cyclonedds-dev cyclonedds-tools
  libfastrtps-dev libfastcdr-dev fastddsgen
  default-jre-headless  # fastddsgen is a Java program; its package does not pull a runtime
  # The Python package (python/, docs/python.md): pybind11 and the Python headers to build the
  # module, numpy for the log's arrays, pandas for DataFrames (optional at run time), pytest for
  # the `python` tests, and nbclient/nbconvert, ipykernel and matplotlib to execute
  # docs/notebooks/quickstart.ipynb in the tests.
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest
  python3-matplotlib python3-nbclient jupyter-nbconvert python3-ipykernel
  bash-completion  # the installed completion of `softservo` (share/bash-completion) and its test
  help2man         # softservo.1, the man page made from `softservo --help`
  man-db           # `man -l softservo.1` in host_install_test (a minimal Debian has no man)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
