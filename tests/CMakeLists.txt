# doctest suites, registered with ctest. Each subfolder adds its executables
# with softservo_add_test().
#
# softservo_add_test(NAME SOURCES src... [LIBRARIES lib...] [LABELS l...] [TIMEOUT s])
function(softservo_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/doctest_main.cpp)
  target_link_libraries(${name} PRIVATE doctest::doctest ${ARG_LIBRARIES})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE
    SOFTSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SOFTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SOFTSERVO_PLUGIN_DIR="${SOFTSERVO_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/tests)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

foreach(area plugins unit methods sim vision integration realtime faults fuzz conformance experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
