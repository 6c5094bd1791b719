# Fault injection, the safety layer and the TCP robot driver (issue 8).
softservo_add_test(fault_tests
  SOURCES test_faults.cpp test_tcp_robot.cpp
  LIBRARIES softservo_framework robots_impl nlohmann_json::nlohmann_json
  LABELS faults TIMEOUT 180)
target_compile_definitions(fault_tests PRIVATE
  SOFTSERVO_ROBOT_SERVER="$<TARGET_FILE:softservo-robot-server>")
add_dependencies(fault_tests softservo-robot-server softservo_testworld softservo_features
  softservo_estimators softservo_controllers softservo_robots)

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
  LABELS faults TIMEOUT 300)
target_compile_definitions(corrupt_plugin_tests PRIVATE
  SOFTSERVO_EXE="$<TARGET_FILE:softservo>"
  SOFTSERVO_CORRUPT_SOURCE="$<TARGET_FILE:softservo_cameras>")
add_dependencies(corrupt_plugin_tests softservo softservo_cameras softservo_testworld softservo_features
  softservo_estimators softservo_controllers)
