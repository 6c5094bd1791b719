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
