# `softservo sweep`: study files, child processes, resume, shards and merge.
# The big studies use configs/linear_point_2dof.toml (well under a second a run).
#
# One executable, one ctest entry per group of test cases, so that each has
# its own timeout and they run in parallel: the study-running cases start
# dozens of `softservo run` processes (about a second of CPU each).
add_executable(sweep_tests test_study_file.cpp test_sweep.cpp test_sweep_outputs.cpp test_study_limits.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../doctest_main.cpp)
target_link_libraries(sweep_tests PRIVATE doctest::doctest softservo_framework tomlplusplus::tomlplusplus)
target_link_libraries(sweep_tests PRIVATE softservo_warnings)
target_compile_definitions(sweep_tests PRIVATE
  SOFTSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SOFTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SOFTSERVO_PLUGIN_DIR="${SOFTSERVO_PLUGIN_OUTPUT_DIR}"
  SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
set_target_properties(sweep_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/tests)
add_dependencies(sweep_tests softservo softservo_testworld softservo_features softservo_estimators softservo_controllers
  dying_robot_plugin)
if(TARGET softservo_sim)  # the study-limits case runs shape tasks
  add_dependencies(sweep_tests softservo_sim softservo_trackers softservo_cameras)
endif()
foreach(part IN ITEMS "files|a group*,shards partition*,study file errors*,results.csv keeps*"
                      "fifty|a 50-case study*" "shards|shards 1/3*" "failures|a case killed*"
                      "oracle|an oracle twin*" "invalid|an invalid study*" "owner|an output directory of another study*"
                      "cannot_write|a sweep that cannot write*" "merge_checks|merge refuses*"
                      "strict|sweep: special files*,case ids:*,a study's size*,a study's varied values*"
                      "limits|the limits reader*,a shape robustness study stays inside*")
  string(REPLACE "|" ";" part "${part}")
  list(GET part 0 name)
  list(GET part 1 filter)
  add_test(NAME sweep_${name} COMMAND sweep_tests "--test-case=${filter}" WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(sweep_${name} PROPERTIES TIMEOUT 1200 LABELS sweep)
  list(APPEND sweep_filters "${filter}")
endforeach()
# A test case that no filter above names would never run: this entry runs
# whatever they leave out (nothing, while the list is complete).
list(JOIN sweep_filters "," sweep_filters)
add_test(NAME sweep_unlisted COMMAND sweep_tests "--test-case-exclude=${sweep_filters}"
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(sweep_unlisted PROPERTIES TIMEOUT 1200 LABELS sweep)

# The study as a Slurm job array with a dependent merge job, under a
# single-node Slurm the script starts on 127.0.0.1 and stops (skipped when
# slurm-wlm or munge is missing).
add_test(NAME sweep_slurm_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:softservo> ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/test-runs/sweep/slurm)
set_tests_properties(sweep_slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS "sweep;slurm")
