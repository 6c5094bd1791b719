# Checks that read the source instead of running it.

# No clang-tidy finding in framework/, sdk/, plugins/ or tools/, with the
# checks of the repository's .clang-tidy, functions over 80 lines among them
# (scripts/check-tidy.sh over this build's compile_commands.json; minutes on
# 2 cores, hence its own label). Not registered in the sanitized tree: the
# source is the same.
find_program(CLANG_TIDY clang-tidy)
if(CLANG_TIDY AND NOT SOFTSERVO_SANITIZE)
  add_test(NAME tidy
    COMMAND ${CMAKE_COMMAND} -E env JOBS=2
            ${PROJECT_SOURCE_DIR}/scripts/check-tidy.sh ${PROJECT_BINARY_DIR})
  # Started first (COST: ctest -j runs the costliest first when it has no
  # timing record yet, as on CI's fresh clone): begun late, its ~10 min on
  # two cores ran on after every other test had ended, and the tests that
  # need both cores (PROCESSORS 2) waited for it.
  set_tests_properties(tidy PROPERTIES LABELS lint TIMEOUT 1800 COST 1000)
endif()

# Every C++ file is formatted as .clang-format says (scripts/check-format.sh).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT AND NOT SOFTSERVO_SANITIZE)
  add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
  set_tests_properties(format PROPERTIES LABELS lint TIMEOUT 300)
endif()
