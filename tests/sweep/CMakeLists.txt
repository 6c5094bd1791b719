# `softservo sweep`: study files, child processes, resume, shards and merge.
# The big studies use configs/linear_point_2dof.toml (well under a second a run).
softservo_add_test(sweep_tests
  SOURCES test_study_file.cpp test_sweep.cpp
  LIBRARIES softservo_framework
  LABELS sweep
  TIMEOUT 600)
target_compile_definitions(sweep_tests PRIVATE SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
add_dependencies(sweep_tests softservo softservo_testworld softservo_features softservo_estimators softservo_controllers
  dying_robot_plugin)

# The study as a Slurm job array with a dependent merge job, under a
# single-node Slurm the script starts on 127.0.0.1 and stops (skipped when
# slurm-wlm or munge is missing).
add_test(NAME sweep_slurm_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:softservo> ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/test-runs/sweep/slurm)
set_tests_properties(sweep_slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS "sweep;slurm")
