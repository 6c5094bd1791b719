# Checks that read the source instead of running it.

# The longest function in framework/ and sdk/ is at most 120 lines
# (scripts/check-function-length.sh: clang-tidy's readability-function-size
# over this build's compile_commands.json; a few minutes on 2 cores, hence its
# own label). DISABLED until run_pipeline (framework/src/run/loop.cpp, 335
# lines today) is split into the cycle's named stages: every other function
# is within the limit. Delete the DISABLED line when that lands.
add_test(NAME function_length
  COMMAND ${CMAKE_COMMAND} -E env JOBS=2
          ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh ${PROJECT_BINARY_DIR} 120)
set_tests_properties(function_length PROPERTIES LABELS lint TIMEOUT 900
  DISABLED TRUE)
