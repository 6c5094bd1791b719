# Programs that ship beside the host.
foreach(tool robot_server sim_node)
  if(tool STREQUAL "sim_node" AND NOT SOFTSERVO_HAVE_ROS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
