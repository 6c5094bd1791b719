# The paper's experiments (Section V) in simulation, one ctest entry per
# pipeline in configs/paper (each runs `softservo run` once, in virtual time,
# and checks its outputs), plus the comparisons across runs, which reuse the
# runs' outputs through ctest fixtures. Labels: experiments, long (built only
# with SOFTSERVO_BUILD_LONG_TESTS).
#   ctest -L experiments -j2
add_executable(experiments_check experiments_check.cpp)
target_link_libraries(experiments_check PRIVATE softservo_doctest_main softservo_framework)
target_link_libraries(experiments_check PRIVATE softservo_warnings)
target_compile_definitions(experiments_check PRIVATE
  SOFTSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SOFTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SOFTSERVO_EXE="$<TARGET_FILE:softservo>")
set_target_properties(experiments_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/tests)
add_dependencies(experiments_check softservo softservo_sim softservo_features softservo_estimators
  softservo_controllers softservo_trackers softservo_cameras)

function(experiment_test name)
  cmake_parse_arguments(ARG "" "" "SETUP;REQUIRES" ${ARGN})
  add_test(NAME experiments.${name} COMMAND experiments_check --test-case=${name} --no-breaks
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(experiments.${name} PROPERTIES LABELS "experiments;long" TIMEOUT 240)
  set(experiment_names ${experiment_names} ${name} PARENT_SCOPE)
  if(ARG_SETUP)
    set_tests_properties(experiments.${name} PROPERTIES FIXTURES_SETUP "${ARG_SETUP}")
  endif()
  if(ARG_REQUIRES)
    set_tests_properties(experiments.${name} PROPERTIES FIXTURES_REQUIRED "${ARG_REQUIRES}")
  endif()
endfunction()

experiment_test(fig08_ls_identify SETUP exp_ls_params)
experiment_test(fig08_ls REQUIRES exp_ls_params)
experiment_test(fig08_b1)
experiment_test(fig08_b1_noisy)
experiment_test(fig08_b2)
experiment_test(fig10_b2 SETUP exp_fig10_b2)
experiment_test(fig10_hw1 SETUP exp_fig10_hw1)
experiment_test(fig10_hw2 SETUP exp_fig10_hw2)
experiment_test(fig10_compare REQUIRES "exp_fig10_b2;exp_fig10_hw1;exp_fig10_hw2")
experiment_test(fig11a)
experiment_test(fig11b)
experiment_test(fig15a)
experiment_test(fig15b)

# A test case of experiments_check that no entry above names would never
# run: this one runs whatever they leave out (nothing, while they name all).
list(JOIN experiment_names "," experiment_names)
add_test(NAME experiments.unlisted COMMAND experiments_check "--test-case-exclude=${experiment_names}" --no-breaks
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(experiments.unlisted PROPERTIES LABELS "experiments;long" TIMEOUT 240)
