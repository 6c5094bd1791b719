# softservo-sim-node2: the simulated world of a pipeline file served as a
# ROS 2 node on Cyclone DDS (docs/ros2.md). Built when Cyclone DDS is
# (cmake/Ros2.cmake). The DDS endpoints and message types are plugins/ros2's;
# the command line and the world's loop tools/sim_node_core's.
add_executable(softservo-sim-node2 main.cpp dds_world_server.cpp)
target_link_libraries(softservo-sim-node2 PRIVATE sim_node_core ros2_impl opencv_core)
target_link_libraries(softservo-sim-node2 PRIVATE softservo_warnings)
set_target_properties(softservo-sim-node2 PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS softservo-sim-node2 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT host)
