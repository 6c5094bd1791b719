# The ROS 1 family (cmake/Ros1.cmake decides whether it is built). ROS
# headers are heavy: they stay in the component .cpp files, one small
# translation unit each; the headers the tests include have none.
# The keys and rules of each part are plugins/ros_common's, shared with ROS 2.
add_library(ros_impl STATIC ros_node.cpp ros_camera.cpp ros_points.cpp ros_velocity.cpp ros_telemetry.cpp)
target_include_directories(ros_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ros_impl PUBLIC softservo::sdk ros_common Threads::Threads PRIVATE softservo::ros1 opencv_core)
target_link_libraries(ros_impl PRIVATE softservo_warnings)
# ROS 1's generated message headers use std::allocator<void>::rebind, which
# C++20 removed: these translation units are C++17 (the SDK headers they
# include are valid C++17; same compiler, same ABI).
set_target_properties(ros_impl PROPERTIES CXX_STANDARD 17)

softservo_add_plugin(softservo_ros SOURCES plugin.cpp LIBRARIES ros_impl)
# roscpp starts threads that live until the process ends (ros_node.hpp):
# the library must never be unloaded under them.
target_link_options(softservo_ros PRIVATE -Wl,-z,nodelete)
# Its conformance test needs a ROS master and a peer: tests/ros provides both.
