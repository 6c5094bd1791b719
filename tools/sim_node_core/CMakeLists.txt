# What softservo-sim-node (ROS 1) and softservo-sim-node2 (ROS 2) share: the
# command line, the pipeline it loads and the world stepped in wall time
# (world_loop.hpp). No middleware header; each node adds its own ports.
add_library(sim_node_core STATIC node_command.cpp world_loop.cpp)
target_include_directories(sim_node_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sim_node_core PUBLIC softservo_framework)
target_link_libraries(sim_node_core PRIVATE softservo_warnings)
