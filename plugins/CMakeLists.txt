# One folder per plugin family; each builds one MODULE library with
# softservo_add_plugin() and, where tests need the classes directly, a static
# "<family>_impl" library the module links.
foreach(family testworld features estimators controllers trackers cameras media robots sim ros_common ros ros2)
  if(family STREQUAL "ros" AND NOT SOFTSERVO_HAVE_ROS)
    continue()  # cmake/Ros1.cmake said why
  endif()
  if(family STREQUAL "ros2" AND NOT SOFTSERVO_HAVE_ROS2)
    continue()  # cmake/Ros2.cmake said why
  endif()
  if(family STREQUAL "ros_common" AND NOT SOFTSERVO_HAVE_ROS AND NOT SOFTSERVO_HAVE_ROS2)
    continue()  # shared by the two ROS families only
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
