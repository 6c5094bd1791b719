# Robot drivers for real (or networked) robots. robots_impl holds the classes
# (tests link it directly); softservo_robots is the plugin the host loads.
add_library(robots_impl STATIC tcp_velocity.cpp robot_link.cpp robot_server_launcher.cpp)
target_include_directories(robots_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robots_impl PUBLIC softservo::sdk Threads::Threads)
target_link_libraries(robots_impl PRIVATE softservo_warnings)
softservo_add_plugin(softservo_robots SOURCES plugin.cpp LIBRARIES robots_impl)
