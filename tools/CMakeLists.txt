# Programs that ship beside the host.
foreach(tool robot_server sim_node ros_telemetry)
  if(tool MATCHES "^(sim_node|ros_telemetry)$" AND NOT SOFTSERVO_HAVE_ROS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
