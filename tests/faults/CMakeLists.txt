# Fault injection and the safety layer, on whole linear (and sponge) runs.
softservo_add_test(fault_tests
  SOURCES test_faults.cpp
  LIBRARIES softservo_framework nlohmann_json::nlohmann_json
  LABELS faults TIMEOUT 180)
add_dependencies(fault_tests softservo_testworld softservo_features softservo_estimators softservo_controllers)

# The TCP robot driver (its watchdog thread) against softservo-robot-server
# and fake servers: label `threads` too, so the ThreadSanitizer run
# (scripts/test-tsan.sh) takes it.
softservo_add_test(tcp_robot_tests
  SOURCES test_tcp_robot.cpp test_tcp_driver_faults.cpp test_robot_server.cpp
  LIBRARIES softservo_framework robots_impl nlohmann_json::nlohmann_json
  LABELS faults threads TIMEOUT 180)
target_compile_definitions(tcp_robot_tests PRIVATE
  SOFTSERVO_ROBOT_SERVER="$<TARGET_FILE:softservo-robot-server>")
# softservo: the SIGINT-while-connecting test runs the binary.
add_dependencies(tcp_robot_tests softservo softservo-robot-server softservo_testworld softservo_features
  softservo_estimators softservo_controllers softservo_robots)

# Protocol fuzz: hostile streams against softservo-robot-server, hostile
# peers against tcp_velocity (127.0.0.1 only).
softservo_add_test(protocol_fuzz_tests
  SOURCES test_protocol_fuzz.cpp
  LIBRARIES robots_impl
  LABELS faults TIMEOUT 240)
target_compile_definitions(protocol_fuzz_tests PRIVATE
  SOFTSERVO_ROBOT_SERVER="$<TARGET_FILE:softservo-robot-server>")
add_dependencies(protocol_fuzz_tests softservo-robot-server)

# Every velocity limit a command passes through holds exactly, as doubles
# (random property checks).
softservo_add_test(command_limit_tests
  SOURCES test_command_limits.cpp
  LIBRARIES softservo_framework controllers_impl
  LABELS faults TIMEOUT 60)

# 1,000 mutated pipeline files through the validation path; a sample through
# the `softservo validate` binary.
softservo_add_test(config_fuzz_tests
  SOURCES test_config_fuzz.cpp
  LIBRARIES softservo_framework
  LABELS faults TIMEOUT 300)
add_dependencies(config_fuzz_tests softservo softservo_testworld softservo_features softservo_estimators
  softservo_controllers)
if(TARGET softservo_sim)
  add_dependencies(fault_tests softservo_sim)  # the sponge case runs when the simulator is built
endif()

add_test(NAME fault_stiffness_x2
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stiffness_step_test.sh $<TARGET_FILE:softservo>
          ${PROJECT_SOURCE_DIR}/configs/faults/sim_stiffness_x2.toml ${PROJECT_BINARY_DIR}/test-runs/stiffness-x2)
set_tests_properties(fault_stiffness_x2 PROPERTIES TIMEOUT 120 LABELS faults)

# Corrupted libraries on the plugin path: skipped by name, never fatal
# (plugin/load_probe.hpp). Copies of the cameras plugin, which the linear
# pipeline it then runs does not use.
softservo_add_test(corrupt_plugin_tests
  SOURCES test_corrupt_plugins.cpp
  LIBRARIES softservo::sdk
  LABELS faults TIMEOUT 300)
target_compile_definitions(corrupt_plugin_tests PRIVATE
  SOFTSERVO_EXE="$<TARGET_FILE:softservo>"
  SOFTSERVO_CORRUPT_SOURCE="$<TARGET_FILE:softservo_cameras>")
add_dependencies(corrupt_plugin_tests softservo softservo_cameras softservo_testworld softservo_features
  softservo_estimators softservo_controllers)

# Outputs that cannot be written (a directory in the way, /dev/full, a full
# tmpfs) are exit 1 with one error line naming the file.
add_test(NAME output_failures
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_failures_test.sh $<TARGET_FILE:softservo>
          ${PROJECT_SOURCE_DIR}/configs/linear_point_2dof.toml ${PROJECT_BINARY_DIR}/test-runs/output-failures)
set_tests_properties(output_failures PROPERTIES TIMEOUT 120 LABELS faults)
