# The robot protocol decoder under libFuzzer.
#
# Configured on its own (scripts/fuzz.sh robot_protocol, clang only):
# builds robot_protocol_fuzzer with -fsanitize=fuzzer,address,undefined.
# Inside the project: builds robot_protocol_replay (the same target with a
# plain main) and replays every file in regressions/ as the ctest
# robot_protocol_fuzz_regressions.
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(softservo_robot_protocol_fuzz CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_executable(robot_protocol_fuzzer robot_protocol_fuzz.cpp)
  target_include_directories(robot_protocol_fuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../sdk/include)
  target_compile_options(robot_protocol_fuzzer PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all -Wall -Wextra)
  target_link_options(robot_protocol_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  return()
endif()

add_executable(robot_protocol_replay robot_protocol_fuzz.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../replay_main.cpp)
target_include_directories(robot_protocol_replay PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
target_link_libraries(robot_protocol_replay PRIVATE softservo_warnings)
set_target_properties(robot_protocol_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/tests)
add_test(NAME robot_protocol_fuzz_regressions
  COMMAND robot_protocol_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set_tests_properties(robot_protocol_fuzz_regressions PROPERTIES TIMEOUT 60 LABELS "faults;fuzz")
