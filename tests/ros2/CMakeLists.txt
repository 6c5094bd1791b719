# The `ros2` label: the ROS 2 plugins and softservo-sim-node2 on a DDS domain
# of each test program's own (a free id in 100..229), bound to the loopback
# interface (dds_harness.hpp); every child process is stopped, even when a
# test fails.
if(NOT SOFTSERVO_HAVE_ROS2)
  add_test(NAME ros2_tests_skipped
    COMMAND ${CMAKE_COMMAND} -E echo "ros2 tests skipped: Cyclone DDS is not installed (scripts/install-deps.sh installs it)")
  set_tests_properties(ros2_tests_skipped PROPERTIES LABELS ros2 SKIP_REGULAR_EXPRESSION "ros2 tests skipped")
  return()
endif()

# What both ROS families share, without a middleware (fast).
softservo_add_test(ros2_shared_rules_test SOURCES shared_rules_test.cpp LIBRARIES ros2_impl LABELS ros2 TIMEOUT 60)
# The components in this process against the test's own DDS peers.
add_library(ros2_test_harness STATIC dds_harness.cpp ${PROJECT_SOURCE_DIR}/tests/ros/ros_harness.cpp)
target_include_directories(ros2_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/ros)
target_link_libraries(ros2_test_harness PRIVATE softservo_warnings)
softservo_add_test(ros2_components_test SOURCES components_test.cpp LIBRARIES ros2_impl ros2_test_harness opencv_core
  LABELS ros2 TIMEOUT 120)
# The cell as processes: the node and the host joined only by DDS.
softservo_add_test(ros2_cell_test SOURCES cell_test.cpp
  LIBRARIES ros2_impl ros2_test_harness nlohmann_json::nlohmann_json LABELS ros2 TIMEOUT 300)
# Two busy processes (the node's world, the host's loop), and wall-clock
# latencies asserted with margins: ctest -j2 runs nothing beside it.
set_tests_properties(ros2_cell_test PROPERTIES PROCESSORS 2)
get_property(in_tree_plugins GLOBAL PROPERTY SOFTSERVO_PLUGINS)
add_dependencies(ros2_cell_test softservo softservo-sim-node2 ${in_tree_plugins})
