cmake_minimum_required(VERSION 3.25)
include(cmake/Version.cmake)
project(softservo VERSION ${SOFTSERVO_VERSION} DESCRIPTION "Model-free visually servoed deformation control" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SOFTSERVO_BUILD_TESTS "Build the doctest suite" ON)
option(SOFTSERVO_BUILD_BENCH "Build the benchmarks" ON)
option(SOFTSERVO_BUILD_LONG_TESTS
  "Build the long tests (label long): the paper's experiments and the whole-task sim/vision runs" ON)
option(SOFTSERVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOFTSERVO_TSAN "Build with ThreadSanitizer (not together with SOFTSERVO_SANITIZE)" OFF)
# A sanitized extension cannot be loaded into a plain interpreter: the
# package is built only without sanitizers.
if(SOFTSERVO_SANITIZE OR SOFTSERVO_TSAN)
  set(python_default OFF)
else()
  set(python_default ON)
endif()
option(SOFTSERVO_BUILD_PYTHON "Build the Python package softservo (python/, docs/python.md)" ${python_default})
if(SOFTSERVO_SANITIZE AND SOFTSERVO_TSAN)
  message(FATAL_ERROR "SOFTSERVO_SANITIZE and SOFTSERVO_TSAN exclude each other: use two build trees")
endif()
# Both sanitizers own the C allocator: nothing may interpose malloc there (the
# conformance kit's allocation counter and the tests that count heap calls).
if(SOFTSERVO_SANITIZE OR SOFTSERVO_TSAN)
  set(SOFTSERVO_SANITIZER_OWNS_MALLOC ON)
else()
  set(SOFTSERVO_SANITIZER_OWNS_MALLOC OFF)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(SOFTSERVO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SOFTSERVO_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Debug information of RelWithDebInfo builds: "full" (-g, CMake's default) or
# "lines" (-g1: line tables only, enough for backtraces and perf, and about a
# third less compile time on the Eigen-heavy units: 20.5 s against 14.5 s of
# CPU for tests/methods/test_more_values_than_axes.cpp). GCC's code does not
# depend on the level (the same disassembly for the sim solver and Broyden),
# so results, and the identity check, are the same. CI builds with "lines".
set(SOFTSERVO_DEBUG_INFO full CACHE STRING "Debug information of RelWithDebInfo builds: full (-g) or lines (-g1)")
set_property(CACHE SOFTSERVO_DEBUG_INFO PROPERTY STRINGS full lines)
if(SOFTSERVO_DEBUG_INFO STREQUAL "lines")
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
elseif(NOT SOFTSERVO_DEBUG_INFO STREQUAL "full")
  message(FATAL_ERROR "SOFTSERVO_DEBUG_INFO is full or lines, not '${SOFTSERVO_DEBUG_INFO}'")
endif()

# Everything lands under build/: the host in bin/, libraries in lib/, plugins
# in lib/softservo/plugins/ — the same relative layout as an install prefix, so
# the host finds its plugins the same way in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(SOFTSERVO_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/softservo/plugins)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(sdk/cmake/softservoPlugin.cmake)
include(cmake/Ros1.cmake)
include(cmake/Ros2.cmake)
# In-tree plugin families install themselves into <prefix>/lib/softservo/plugins.
set(SOFTSERVO_INSTALL_PLUGINS ON)

add_subdirectory(sdk)
add_subdirectory(framework)
add_subdirectory(plugins)
if(SOFTSERVO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()

if(SOFTSERVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTSERVO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# cmake --install: headers, SDK, host, plugins and the CMake package.
include(cmake/Install.cmake)
