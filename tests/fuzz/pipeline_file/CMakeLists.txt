# The pipeline-file reader under libFuzzer.
#
# Configured on its own (scripts/fuzz.sh pipeline_file, clang only): builds
# pipeline_file_fuzzer from the reader's sources (framework/src/config, the
# registry it resolves against with its messages, the SDK's parameter code) with
# -fsanitize=fuzzer,address,undefined. Inside the project: builds
# pipeline_file_replay (the same target with a plain main, against the
# framework library) and replays every file in regressions/ as the ctest
# pipeline_file_fuzz_regressions.
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(softservo_pipeline_file_fuzz CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(root ${CMAKE_CURRENT_SOURCE_DIR}/../../..)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(OpenCV 4.6 REQUIRED COMPONENTS core)
  find_package(Boost 1.74 REQUIRED)
  find_package(tomlplusplus 3.3 REQUIRED)
  find_package(fmt 9 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Threads REQUIRED)
  file(GLOB reader_sources ${root}/framework/src/config/*.cpp ${root}/framework/src/plugin/*.cpp
    ${root}/framework/src/util/suggest.cpp ${root}/framework/src/util/checked_file.cpp
    ${root}/framework/src/util/messages.cpp ${root}/sdk/src/*.cpp)
  add_executable(pipeline_file_fuzzer pipeline_file_fuzz.cpp ${reader_sources})
  target_include_directories(pipeline_file_fuzzer PRIVATE ${root}/framework/src ${root}/sdk/include ${root}/sdk/src)
  target_compile_definitions(pipeline_file_fuzzer PRIVATE SOFTSERVO_BUILD_PLUGIN_DIR="")
  target_link_libraries(pipeline_file_fuzzer PRIVATE Eigen3::Eigen opencv_core Boost::headers tomlplusplus::tomlplusplus
    fmt::fmt nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
  target_compile_options(pipeline_file_fuzzer PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all)
  target_link_options(pipeline_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  return()
endif()

add_executable(pipeline_file_replay pipeline_file_fuzz.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../replay_main.cpp)
target_link_libraries(pipeline_file_replay PRIVATE softservo_framework)
target_link_libraries(pipeline_file_replay PRIVATE softservo_warnings)
set_target_properties(pipeline_file_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/tests)
add_test(NAME pipeline_file_fuzz_regressions
  COMMAND pipeline_file_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set_tests_properties(pipeline_file_fuzz_regressions PROPERTIES TIMEOUT 60 LABELS "faults;fuzz")
