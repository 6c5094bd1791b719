# cmake -DSOURCE_DIR=... -P test_file_names.cmake
#
# One naming scheme for C++ test sources (docs/architecture.md §8): a test
# is tests/<area>/test_<subject>.cpp. Fails with one line per source named
# the other way round (<subject>_test.cpp, <subject>_tests.cpp).
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "test_file_names: -DSOURCE_DIR=... is required")
endif()

file(GLOB_RECURSE suffixed RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/tests/*_test.cpp ${SOURCE_DIR}/tests/*_tests.cpp)
foreach(f IN LISTS suffixed)
  get_filename_component(dir ${f} DIRECTORY)
  get_filename_component(name ${f} NAME_WE)
  string(REGEX REPLACE "_tests?$" "" subject ${name})
  message("${f}: a C++ test source is named test_<subject>.cpp: rename it to ${dir}/test_${subject}.cpp")
endforeach()
list(LENGTH suffixed n)
if(n GREATER 0)
  message(FATAL_ERROR "test_file_names: ${n} test source(s) named against the scheme")
endif()
