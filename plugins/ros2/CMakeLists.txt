# The ROS 2 family on Cyclone DDS (cmake/Ros2.cmake decides whether it is
# built; docs/ros2.md).
#
# The message types come from the IDL in idl/ (ROS 2's .msg layouts, in the
# modules and names rosidl's DDS type support gives them), compiled by
# Cyclone's idlc into C at build time: nothing generated is kept in the tree.
set(SOFTSERVO_ROS2_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl CACHE INTERNAL "the ROS 2 message IDL")
set(SOFTSERVO_ROS2_IDL builtin_interfaces std_msgs geometry_msgs sensor_msgs visualization_msgs
  CACHE INTERNAL "the ROS 2 message IDL files, without .idl")
set(gen ${CMAKE_CURRENT_BINARY_DIR}/idl_c)
set(generated)
foreach(idl ${SOFTSERVO_ROS2_IDL})
  add_custom_command(
    OUTPUT ${gen}/${idl}.c ${gen}/${idl}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    # -x final: ROS 2's types are final (XCDR1, as every rmw writes them).
    COMMAND ${SOFTSERVO_ROS2_IDLC} -l c -x final -I ${SOFTSERVO_ROS2_IDL_DIR} -o ${gen}
            ${SOFTSERVO_ROS2_IDL_DIR}/${idl}.idl
    DEPENDS ${SOFTSERVO_ROS2_IDL_DIR}/${idl}.idl
    COMMENT "idlc ${idl}.idl"
    VERBATIM)
  list(APPEND generated ${gen}/${idl}.c)
endforeach()
# Every IDL file includes others: regenerate all when any changes.
foreach(idl ${SOFTSERVO_ROS2_IDL})
  foreach(dep ${SOFTSERVO_ROS2_IDL})
    set_property(SOURCE ${gen}/${idl}.c APPEND PROPERTY OBJECT_DEPENDS ${SOFTSERVO_ROS2_IDL_DIR}/${dep}.idl)
  endforeach()
endforeach()
add_library(ros2_msgs STATIC ${generated})
target_include_directories(ros2_msgs SYSTEM PUBLIC ${gen})
target_link_libraries(ros2_msgs PUBLIC CycloneDDS::ddsc)

add_library(ros2_impl STATIC ros2_names.cpp ros2_settings.cpp dds_endpoint.cpp ros2_camera.cpp ros2_points.cpp
  ros2_velocity.cpp ros2_telemetry.cpp)
target_include_directories(ros2_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ros2_impl PUBLIC softservo::sdk ros_common ros2_msgs CycloneDDS::ddsc Threads::Threads
  PRIVATE opencv_core)
target_link_libraries(ros2_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_ros2 SOURCES plugin.cpp LIBRARIES ros2_impl)
# Cyclone's threads call the subscriptions' listeners: the library is never
# unloaded under them.
target_link_options(softservo_ros2 PRIVATE -Wl,-z,nodelete)
# Its conformance test needs peers: tests/ros2 provides them.
