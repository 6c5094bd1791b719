# softservo-sim-node: the simulated world of a pipeline file served as a
# ROS 1 node (docs/ros.md). Built when ROS is (cmake/Ros1.cmake). main.cpp
# has no ROS header; world_server.cpp is the ROS side; the rest is
# tools/sim_node_core's, shared with softservo-sim-node2.
add_executable(softservo-sim-node main.cpp world_server.cpp)
target_link_libraries(softservo-sim-node PRIVATE sim_node_core softservo::ros1 opencv_core)
target_link_libraries(softservo-sim-node PRIVATE softservo_warnings)
# ROS 1's message headers need C++17 (std::allocator<void>::rebind is gone in
# C++20): the ROS side is compiled as C++17, main.cpp with the framework's C++20.
set_source_files_properties(world_server.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
set_target_properties(softservo-sim-node PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS softservo-sim-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT host)
