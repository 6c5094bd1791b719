# Programs that ship beside the host.
foreach(tool robot_server sim_node_core sim_node sim_node2)
  if(tool STREQUAL "sim_node" AND NOT SOFTSERVO_HAVE_ROS)
    continue()  # cmake/Ros1.cmake said why
  endif()
  if(tool STREQUAL "sim_node2" AND NOT SOFTSERVO_HAVE_ROS2)
    continue()  # cmake/Ros2.cmake said why
  endif()
  if(tool STREQUAL "sim_node_core" AND NOT SOFTSERVO_HAVE_ROS AND NOT SOFTSERVO_HAVE_ROS2)
    continue()  # shared by the two simulation nodes only
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
