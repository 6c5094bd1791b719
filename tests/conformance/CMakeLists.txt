# Conformance: every in-tree plugin library passes `softservo conformance`;
# each deliberately broken plugin fails on the check it was built to break
# and on no other; the installed SDK builds the example and the scaffolds.

# One ctest per in-tree plugin library (whatever families exist in this tree).
# Known failures, tracked in the issues and shown as KNOWN in the output:
#   none: broyden:bounded-noise was one until the dead zone and the absolute
#   bound of the online estimators; lucas_kanade:no-alloc and
#   video:no-alloc until cameras and trackers got the [acquire] rule (their
#   check is heap-steady, softservo/component.hpp).
# Untested on purpose (every check of their kind skipped, shown as UNTESTED):
#   the sim components other than the world are made only inside a pipeline
#   with a [world] (tests/sim runs them there); `device` needs a V4L2 camera,
#   which a build machine does not have; least_squares constructs only from
#   identified data (trait needs-data; tests/methods test_least_squares runs
#   it); media.display needs a graphical session (checked below under xvfb).
set(untested_ok_softservo_estimators least_squares)
set(untested_ok_softservo_media media.display)
set(untested_ok_softservo_sim sim.arm sim.rotary sim.camera sim.truth sim.outline sim.oracle)
set(untested_ok_softservo_cameras device)
# Under AddressSanitizer the allocation-counting checks skip (ASan owns
# malloc), and the testworld's `linear` tracker, which computes s from x and
# so skips every image check, has no other check left.
if(SOFTSERVO_SANITIZE)
  set(untested_ok_softservo_testworld linear)
endif()
# tcp_velocity is checked against the reference fake peer on a UNIX socket
# in the directory the kit gives each robot check.
set(peer_softservo_robots "softservo-robot-server --socket {dir}/robot.sock --report")
set(set_softservo_robots socket=robot.sock)
get_property(in_tree_plugins GLOBAL PROPERTY SOFTSERVO_PLUGINS)
foreach(plugin IN LISTS in_tree_plugins)
  if(plugin STREQUAL "softservo_ros")
    continue()  # needs a ROS master and a peer node: tests/ros runs it with both
  endif()
  if(plugin STREQUAL "softservo_ros2")
    continue()  # needs DDS peers on a test domain: tests/ros2 (ros2_cell_test) runs it with the sim node
  endif()
  softservo_add_conformance_test(${plugin} KNOWN_FAILURES ${known_failures_${plugin}}
    UNTESTED_OK ${untested_ok_${plugin}} PEER ${peer_${plugin}} SET ${set_${plugin}})
endforeach()

# The SDK's example robot driver passes with the reference peer; the same
# ctest without a peer goes UNTESTED (every robot check skipped), and fails.
softservo_add_conformance_test(socket_robot_example TARGET socket_robot
  PEER "softservo-robot-server --socket {dir}/robot.sock --report")
softservo_add_conformance_test(socket_robot_without_peer TARGET socket_robot)
set_tests_properties(conformance.socket_robot_without_peer PROPERTIES WILL_FAIL TRUE)

# media.display opens a window: without a graphical session its checks are
# skipped (trait needs-display), so the library is checked once more under
# a virtual X server (the packages xvfb and xauth), where they run.
find_program(XVFB_RUN xvfb-run)
if(TARGET softservo_media AND XVFB_RUN)
  add_test(NAME conformance.softservo_media.display
    COMMAND ${XVFB_RUN} -a $<TARGET_FILE:softservo> conformance $<TARGET_FILE:softservo_media>)
  set_tests_properties(conformance.softservo_media.display PROPERTIES LABELS conformance TIMEOUT 300)
endif()

# The broken plugins throw, abort and crash on purpose inside forked checks;
# under AddressSanitizer its own signal handling changes what the parent
# sees, so the bites are proved in the normal build only.
if(NOT SOFTSERVO_SANITIZE)
  softservo_add_test(conformance_bites_test
    SOURCES test_bites.cpp
    LIBRARIES softservo::sdk
    LABELS conformance
    TIMEOUT 900)  # 290 s on a loaded 2-core machine: the robot drivers' peer checks, a 50 ms observer
  target_compile_definitions(conformance_bites_test PRIVATE SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
  add_dependencies(conformance_bites_test softservo softservo-robot-server conformance_test_plugins good_plugin
    incomplete_descriptor_plugin
    unknown_kind_plugin)
endif()

# Install into a temporary prefix, then build against it as an outsider.
# Needs everything built (cmake --install installs every target). Packaging,
# not memory: the normal build proves it (the sanitized run skips it).
if(NOT SOFTSERVO_SANITIZE)
add_test(NAME sdk_install_test
  COMMAND ${CMAKE_COMMAND} -E env CMAKE=${CMAKE_COMMAND} CMAKE_GENERATOR=${CMAKE_GENERATOR}
          sh ${CMAKE_CURRENT_SOURCE_DIR}/sdk_install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk_install_test PROPERTIES LABELS "conformance;install" TIMEOUT 240)
add_test(NAME scaffold_kinds_test
  COMMAND ${CMAKE_COMMAND} -E env CMAKE=${CMAKE_COMMAND} CMAKE_GENERATOR=${CMAKE_GENERATOR}
          sh ${CMAKE_CURRENT_SOURCE_DIR}/scaffold_kinds_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(scaffold_kinds_test PROPERTIES LABELS "conformance;install" TIMEOUT 300)
endif()
