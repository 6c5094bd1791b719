# What the ROS 1 (plugins/ros) and ROS 2 (plugins/ros2) families share: the
# keys and safety rules of each part, the axis mapping, image conversion and
# the telemetry hand-over. No ROS or DDS header: plain C++17 (the ROS 1
# translation units that include these headers are C++17, cmake/Ros1.cmake).
add_library(ros_common STATIC axis_mapping.cpp wall_clock.cpp input_rules.cpp image_encoding.cpp camera_core.cpp points_core.cpp
  velocity_core.cpp telemetry_core.cpp markers.cpp)
target_include_directories(ros_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ros_common PUBLIC softservo::sdk Threads::Threads opencv_core PRIVATE opencv_imgproc)
target_link_libraries(ros_common PRIVATE softservo_warnings)
