# The host depends on the SDK alone: no framework source includes a plugin
# header, and neither the host library nor the host program links, directly
# or through another target, a library defined under plugins/. A plugin is
# something the host loads, never something it is built from.
#
# The link closure is only known here, at configure time; it is written to a
# file the test reads, so a new link shows up as soon as CMake re-runs.
set(plugins_dir ${PROJECT_SOURCE_DIR}/plugins)

# Every in-tree target T reaches (T included), as "name;source_dir" pairs.
function(softservo_link_closure out)
  set(todo ${ARGN})
  set(seen "")
  set(result "")
  while(todo)
    list(POP_FRONT todo item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    string(REGEX REPLACE "^\\$<LINK_LIBRARY:[A-Z_]+,(.*)>$" "\\1" item "${item}")
    if(NOT TARGET "${item}" OR item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${item}")
    get_target_property(aliased "${item}" ALIASED_TARGET)
    if(aliased)
      list(APPEND todo "${aliased}")
      continue()
    endif()
    get_target_property(imported "${item}" IMPORTED)
    if(imported)
      continue()
    endif()
    get_target_property(dir "${item}" SOURCE_DIR)
    list(APPEND result "${item}=${dir}")
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(libs "${item}" ${property})
      if(libs)
        list(APPEND todo ${libs})
      endif()
    endforeach()
  endwhile()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

set(host_targets softservo_framework softservo_host softservo)
if(TARGET softservo_python)
  list(APPEND host_targets softservo_python)
endif()
softservo_link_closure(host_closure ${host_targets})
list(JOIN host_closure "\n" host_closure_text)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/host_link_closure.txt "${host_closure_text}\n")

add_test(NAME host_depends_on_sdk_only
  COMMAND ${CMAKE_COMMAND}
          -DFRAMEWORK_DIR=${PROJECT_SOURCE_DIR}/framework
          -DPLUGINS_DIR=${plugins_dir}
          -DLINK_CLOSURE=${CMAKE_CURRENT_BINARY_DIR}/host_link_closure.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/host_depends_on_sdk_only.cmake)
set_tests_properties(host_depends_on_sdk_only PROPERTIES LABELS unit TIMEOUT 60)

# One observer concept (softservo::Observer) and one loader (the registry):
# no trace of the host's old CycleObserver or of a second dlopen path.
add_test(NAME one_observer_concept
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DFRAMEWORK_DIR=${PROJECT_SOURCE_DIR}/framework
          -P ${CMAKE_CURRENT_SOURCE_DIR}/one_observer_concept.cmake)
set_tests_properties(one_observer_concept PROPERTIES LABELS unit TIMEOUT 60)

# The kinds table (softservo/kinds.hpp) is the only list of the component
# kinds: no other source names three of them as a list, an if-chain or a
# switch of its own (kinds_listed_once.sh says what counts).
set(kinds_table ${PROJECT_SOURCE_DIR}/sdk/include/softservo/kinds.hpp)
set(kinds_scanned sdk framework plugins tools bench tests scripts cmake CMakeLists.txt)
list(TRANSFORM kinds_scanned PREPEND ${PROJECT_SOURCE_DIR}/)
add_test(NAME kinds_listed_once
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kinds_listed_once.sh --skip ${CMAKE_CURRENT_SOURCE_DIR}/kinds_fixture
          ${kinds_table} ${kinds_scanned})
set_tests_properties(kinds_listed_once PROPERTIES LABELS unit TIMEOUT 60)

# ...and the check finds such lists: kinds_fixture/ has one of each shape it
# must report (lists.cpp, lists.sh) and single mentions it must not (clean.cpp).
set(kinds_fixture ${CMAKE_CURRENT_SOURCE_DIR}/kinds_fixture)
add_test(NAME kinds_listed_once_finds_lists
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kinds_listed_once.sh ${kinds_table} ${kinds_fixture})
set_tests_properties(kinds_listed_once_finds_lists PROPERTIES LABELS unit TIMEOUT 60
  PASS_REGULAR_EXPRESSION "lists\\.cpp:1: names the kinds .*lists\\.cpp:4: switches .*lists\\.sh:3: names the kinds .*3 place\\(s\\)"
  FAIL_REGULAR_EXPRESSION "clean\\.cpp")

# One CSV reader (softservo/csv.hpp), one way to start a child process
# (softservo/process.hpp) and the log's column names in one table
# (run/log_columns.cpp): product code has no popen, no fork of its own, no
# comma splitting by hand, and no reader of log.csv that spells a column.
add_test(NAME one_reader_one_launcher
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/one_reader_one_launcher.cmake)
set_tests_properties(one_reader_one_launcher PROPERTIES LABELS unit TIMEOUT 120)

# One naming scheme for C++ test sources: test_<subject>.cpp.
add_test(NAME test_file_names
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/test_file_names.cmake)
set_tests_properties(test_file_names PROPERTIES LABELS unit TIMEOUT 60)

# The host's messages through one printer (util/messages.hpp).
add_test(NAME one_message_printer
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/one_message_printer.cmake)
set_tests_properties(one_message_printer PROPERTIES LABELS unit TIMEOUT 60)

# Every shipped pipeline states its robots' velocity limit and workspace box
# in [safety] (validate only: read, resolved and built, nothing runs).
softservo_add_test(shipped_configs_state_limits
  SOURCES test_config_limits.cpp
  LIBRARIES softservo_framework tomlplusplus::tomlplusplus
  LABELS unit TIMEOUT 120)
get_property(config_limit_plugins GLOBAL PROPERTY SOFTSERVO_PLUGINS)
add_dependencies(shipped_configs_state_limits ${config_limit_plugins})
