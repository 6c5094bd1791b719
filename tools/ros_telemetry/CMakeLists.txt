# softservo-ros-telemetry: a run's telemetry as ROS topics, read from the
# run's log.csv as the host writes it (docs/ros.md). Built with ROS only.
add_executable(softservo-ros-telemetry main.cpp csv_tail.cpp)
target_link_libraries(softservo-ros-telemetry PRIVATE softservo::ros1)
target_compile_options(softservo-ros-telemetry PRIVATE -Wall -Wextra)
set_target_properties(softservo-ros-telemetry PROPERTIES CXX_STANDARD 17)  # ROS 1's message headers
install(TARGETS softservo-ros-telemetry RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT host)
