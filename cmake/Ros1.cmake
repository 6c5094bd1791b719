# ROS 1 (Debian 12's packages, installed by scripts/install-deps.sh): the C++
# client and the message headers through pkg-config. Defines the imported
# target softservo::ros1 and SOFTSERVO_HAVE_ROS; plugins/ros,
# tools/sim_node and tests/ros are built only when it is ON.
#
# image_transport's own .pc requires `pluginlib`, which Debian 12 ships
# without a .pc (its pluginlib-dev is the ament flavour), so image_transport
# is found by header and library instead.
option(SOFTSERVO_WITH_ROS "Build the ROS 1 plugins and softservo-sim-node when ROS is installed" ON)
set(SOFTSERVO_HAVE_ROS OFF)
if(SOFTSERVO_WITH_ROS)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(SOFTSERVO_ROS1 QUIET IMPORTED_TARGET roscpp cv_bridge std_msgs geometry_msgs sensor_msgs
      visualization_msgs)
  endif()
  find_path(SOFTSERVO_IMAGE_TRANSPORT_INCLUDE image_transport/image_transport.h)
  find_library(SOFTSERVO_IMAGE_TRANSPORT_LIBRARY image_transport)
  if(SOFTSERVO_ROS1_FOUND AND SOFTSERVO_IMAGE_TRANSPORT_INCLUDE AND SOFTSERVO_IMAGE_TRANSPORT_LIBRARY)
    set(SOFTSERVO_HAVE_ROS ON)
    add_library(softservo_ros1 INTERFACE)
    target_link_libraries(softservo_ros1 INTERFACE PkgConfig::SOFTSERVO_ROS1 ${SOFTSERVO_IMAGE_TRANSPORT_LIBRARY})
    target_include_directories(softservo_ros1 SYSTEM INTERFACE ${SOFTSERVO_IMAGE_TRANSPORT_INCLUDE})
    add_library(softservo::ros1 ALIAS softservo_ros1)
    message(STATUS "ROS 1 found (roscpp ${SOFTSERVO_ROS1_roscpp_VERSION}): building plugins/ros and softservo-sim-node")
  else()
    message(STATUS "ROS 1 not found (roscpp, cv_bridge, image_transport, message headers incl. visualization_msgs): plugins/ros, "
                   "softservo-sim-node and the ros tests are not built; scripts/install-deps.sh installs them")
  endif()
else()
  message(STATUS "ROS 1 plugins disabled (SOFTSERVO_WITH_ROS=OFF)")
endif()
