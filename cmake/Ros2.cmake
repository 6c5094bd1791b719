# ROS 2 over DDS (Debian 12's packages, installed by scripts/install-deps.sh).
# Debian packages no rclcpp, but it packages Eclipse Cyclone DDS 0.10 — the
# DDS of ROS 2 Humble's rmw_cyclonedds_cpp — with its IDL compiler: the
# ros2.* plugins and softservo-sim-node2 speak ROS 2's topic names, types and
# QoS on it (docs/ros2.md). Defines SOFTSERVO_HAVE_ROS2 (plugins/ros2,
# tools/sim_node2 and tests/ros2 are built when it is ON) and
# SOFTSERVO_ROS2_IDLC (the IDL compiler).
#
# eProsima Fast DDS 2.9 with fastddsgen (ROS 2's default DDS) is only for
# the test that a second vendor's participant sees and drives the cell:
# SOFTSERVO_HAVE_FASTDDS, SOFTSERVO_FASTDDSGEN.
option(SOFTSERVO_WITH_ROS2 "Build the ROS 2 (Cyclone DDS) plugins and softservo-sim-node2 when Cyclone DDS is installed"
  ON)
set(SOFTSERVO_HAVE_ROS2 OFF)
set(SOFTSERVO_HAVE_FASTDDS OFF)
if(SOFTSERVO_WITH_ROS2)
  find_package(CycloneDDS 0.10 CONFIG QUIET)
  find_program(SOFTSERVO_ROS2_IDLC idlc)
  if(CycloneDDS_FOUND AND TARGET CycloneDDS::ddsc AND SOFTSERVO_ROS2_IDLC)
    set(SOFTSERVO_HAVE_ROS2 ON)
    enable_language(C)  # idlc generates the message types as C (plugins/ros2)
    message(STATUS "Cyclone DDS found (${CycloneDDS_VERSION}): building plugins/ros2 and softservo-sim-node2")
  else()
    message(STATUS "Cyclone DDS not found (cyclonedds-dev, cyclonedds-tools' idlc): plugins/ros2, "
                   "softservo-sim-node2 and the ros2 tests are not built; scripts/install-deps.sh installs them")
  endif()
  find_package(fastrtps CONFIG QUIET)
  find_package(fastcdr CONFIG QUIET)
  find_program(SOFTSERVO_FASTDDSGEN fastddsgen)
  find_program(SOFTSERVO_JAVA java)  # fastddsgen runs on it
  if(SOFTSERVO_HAVE_ROS2 AND fastrtps_FOUND AND fastcdr_FOUND AND SOFTSERVO_FASTDDSGEN AND SOFTSERVO_JAVA)
    set(SOFTSERVO_HAVE_FASTDDS ON)
    message(STATUS "Fast DDS found (${fastrtps_VERSION}): the ros2 tests include a Fast DDS peer")
  elseif(SOFTSERVO_HAVE_ROS2)
    message(STATUS "Fast DDS not found (libfastrtps-dev, libfastcdr-dev, fastddsgen, java): the ros2 tests run without "
                   "their second-vendor peer")
  endif()
else()
  message(STATUS "ROS 2 plugins disabled (SOFTSERVO_WITH_ROS2=OFF)")
endif()
