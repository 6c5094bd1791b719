# Image stamp to published command over loopback ROS (the cell of
# configs/ros/), printed next to the same pipeline in one process.
if(NOT SOFTSERVO_HAVE_ROS)
  return()
endif()
softservo_add_bench(bench_ros_latency SOURCES ros_latency.cpp ${PROJECT_SOURCE_DIR}/tests/ros/ros_harness.cpp)
target_include_directories(bench_ros_latency PRIVATE ${PROJECT_SOURCE_DIR}/tests/ros ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_ros_latency PRIVATE nlohmann_json::nlohmann_json softservo::sdk)
target_compile_definitions(bench_ros_latency PRIVATE SOFTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(bench_ros_latency softservo softservo-sim-node)
