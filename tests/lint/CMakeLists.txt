# Checks that read the source instead of running it.

# The longest function in framework/ and sdk/ is at most 120 lines
# (scripts/check-function-length.sh: clang-tidy's readability-function-size
# over this build's compile_commands.json; a few minutes on 2 cores, hence its
# own label). Not registered in the sanitized tree: the source is the same.
find_program(CLANG_TIDY clang-tidy)
if(CLANG_TIDY AND NOT SOFTSERVO_SANITIZE)
  add_test(NAME function_length
    COMMAND ${CMAKE_COMMAND} -E env JOBS=2
            ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh ${PROJECT_BINARY_DIR} 120)
  set_tests_properties(function_length PROPERTIES LABELS lint TIMEOUT 900)
endif()

# Every C++ file is formatted as .clang-format says (scripts/check-format.sh).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT AND NOT SOFTSERVO_SANITIZE)
  add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
  set_tests_properties(format PROPERTIES LABELS lint TIMEOUT 300)
endif()
