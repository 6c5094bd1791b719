# doctest suites, registered with ctest. Each subfolder adds its executables
# with softservo_add_test().
#
# softservo_add_test(NAME SOURCES src... [LIBRARIES lib...] [LABELS l...] [TIMEOUT s] [LONG])
#
# LONG marks a run of a whole task (minutes under a sanitizer, not seconds):
# it gets the label `long`, and is neither built nor registered when
# SOFTSERVO_BUILD_LONG_TESTS is OFF (the sanitized run, scripts/test-sanitized.sh).

# Never a unity build (the sanitizer trees set CMAKE_UNITY_BUILD for the
# code they test): a test file stands alone, with file-local helpers whose
# names other test files use too (error_of, first_line, ...).
set(CMAKE_UNITY_BUILD OFF)

# doctest's main() once, not once per test program (it is the slowest
# translation unit of the suite).
add_library(softservo_doctest_main STATIC doctest_main.cpp)
target_link_libraries(softservo_doctest_main PUBLIC doctest::doctest)
if(SOFTSERVO_TSAN)  # OpenCV's loops on the calling thread (doctest_main.cpp says why)
  target_compile_definitions(softservo_doctest_main PRIVATE SOFTSERVO_OPENCV_SERIAL)
  target_link_libraries(softservo_doctest_main PUBLIC opencv_core)
endif()

function(softservo_add_test name)
  cmake_parse_arguments(ARG "LONG" "TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  if(ARG_LONG)
    if(NOT SOFTSERVO_BUILD_LONG_TESTS)
      return()
    endif()
    list(APPEND ARG_LABELS long)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE softservo_doctest_main ${ARG_LIBRARIES})
  target_link_libraries(${name} PRIVATE softservo_warnings)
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

# A sanitized build (scripts/test-sanitized.sh) proves what handles untrusted
# input and memory: the unit, fault, fuzz and conformance tests — the last
# run every plugin library through its checks under the sanitizer. The
# method, simulator, vision and real-time suites prove behaviour, which the
# normal build does; they are neither built nor run there.
if(SOFTSERVO_SANITIZE)
  set(areas plugins unit architecture faults fuzz conformance)
else()
  set(areas plugins unit architecture methods sim vision integration realtime faults fuzz conformance lint ros ros2)
endif()
if(SOFTSERVO_BUILD_PYTHON)
  list(APPEND areas python)  # the Python package, the notebook, and the host library installed
endif()
if(SOFTSERVO_BUILD_LONG_TESTS)
  list(APPEND areas experiments sweep identity)  # every test there runs whole tasks
endif()
foreach(area IN LISTS areas)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
