# softservo-robot-server: the reference server of the robot protocol, a
# simulated arm the tcp_velocity driver is tested against over a real socket.
add_executable(softservo-robot-server main.cpp)
target_include_directories(softservo-robot-server PRIVATE ${PROJECT_SOURCE_DIR}/plugins/robots/protocol)
target_link_libraries(softservo-robot-server PRIVATE softservo_warnings)
