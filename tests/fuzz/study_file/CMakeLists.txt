# The study-file reader under libFuzzer.
#
# Configured on its own (scripts/fuzz.sh study_file, clang only): builds
# study_file_fuzzer from the reader's sources (framework/src/sweep/study.cpp
# and toml_text.cpp, the nesting cap of framework/src/config, the file and
# suggestion helpers of framework/src/util) with
# -fsanitize=fuzzer,address,undefined. Inside the project: builds
# study_file_replay (the same target with a plain main, against the
# framework library) and replays every file in regressions/ as the ctest
# study_file_fuzz_regressions.
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(softservo_study_file_fuzz CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(root ${CMAKE_CURRENT_SOURCE_DIR}/../../..)
  find_package(tomlplusplus 3.3 REQUIRED)
  find_package(fmt 9 REQUIRED)
  set(reader_sources ${root}/framework/src/sweep/study.cpp ${root}/framework/src/sweep/toml_text.cpp
    ${root}/framework/src/config/key_depth.cpp ${root}/framework/src/util/suggest.cpp
    ${root}/framework/src/util/checked_file.cpp)
  add_executable(study_file_fuzzer study_file_fuzz.cpp ${reader_sources})
  target_include_directories(study_file_fuzzer PRIVATE ${root}/framework/src ${root}/sdk/include ${root}/sdk/src)
  target_link_libraries(study_file_fuzzer PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
  target_compile_options(study_file_fuzzer PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all)
  target_link_options(study_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  return()
endif()

add_executable(study_file_replay study_file_fuzz.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../replay_main.cpp)
target_link_libraries(study_file_replay PRIVATE softservo_framework)
target_link_libraries(study_file_replay PRIVATE softservo_warnings)
set_target_properties(study_file_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/tests)
add_test(NAME study_file_fuzz_regressions
  COMMAND study_file_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(study_file_fuzz_regressions PROPERTIES TIMEOUT 60 LABELS "faults;fuzz")
