# softservo-robot-server: the reference server of the robot protocol, a
# simulated arm the tcp_velocity driver is tested against over a real socket,
# and the reference fake peer of `softservo conformance --peer` (installed
# with the SDK: a plugin author checks a driver against it).
add_executable(softservo-robot-server main.cpp)
target_include_directories(softservo-robot-server PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
target_link_libraries(softservo-robot-server PRIVATE softservo_warnings)
include(GNUInstallDirs)
set_target_properties(softservo-robot-server PROPERTIES EXPORT_NAME robot-server)
install(TARGETS softservo-robot-server EXPORT softservoTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sdk)
