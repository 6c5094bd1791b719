# The `ros` label: the ROS 1 plugins and softservo-sim-node against a real
# roscore each test program starts on 127.0.0.1 with a free port
# (ros_harness.hpp), and stops, even when a test fails.
if(NOT SOFTSERVO_HAVE_ROS)
  add_test(NAME ros_tests_skipped
    COMMAND ${CMAKE_COMMAND} -E echo "ros tests skipped: ROS 1 is not installed (scripts/install-deps.sh installs it)")
  set_tests_properties(ros_tests_skipped PROPERTIES LABELS ros SKIP_REGULAR_EXPRESSION "ros tests skipped")
  return()
endif()

# The components in this process (fault paths and their latency, axis
# mapping), then the cell as processes. ROS headers: C++17 (cmake/Ros1.cmake).
softservo_add_test(ros_components_test SOURCES ros_harness.cpp test_components.cpp test_axis_mapping.cpp
  LIBRARIES ros_impl softservo::ros1 opencv_core LABELS ros TIMEOUT 120)
softservo_add_test(ros_cell_test SOURCES ros_harness.cpp test_cell.cpp
  LIBRARIES ros_impl softservo::ros1 nlohmann_json::nlohmann_json LABELS ros TIMEOUT 240)
# Malformed input through the roscore: each refused with a fault naming its
# rule, zero velocity last (ros.camera and ros.points in the host, ros.velocity here).
softservo_add_test(ros_malformed_input_test SOURCES ros_harness.cpp test_malformed_input.cpp
  LIBRARIES ros_impl softservo::ros1 nlohmann_json::nlohmann_json LABELS ros TIMEOUT 300)
foreach(t ros_components_test ros_cell_test ros_malformed_input_test)
  set_target_properties(${t} PROPERTIES CXX_STANDARD 17)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/ros)
endforeach()
# The cell keeps two processes busy (the node's world, the host's loop) and
# asserts wall-clock latencies: ctest -j2 runs nothing beside it.
set_tests_properties(ros_cell_test PROPERTIES PROCESSORS 2)
get_property(in_tree_plugins GLOBAL PROPERTY SOFTSERVO_PLUGINS)
add_dependencies(ros_cell_test softservo softservo-sim-node ${in_tree_plugins})
add_dependencies(ros_malformed_input_test softservo ${in_tree_plugins})
