# cmake -DFRAMEWORK_DIR=... -DPLUGINS_DIR=... -DLINK_CLOSURE=... -P host_depends_on_sdk_only.cmake
#
# Fails (one line per offence) when a framework source includes a header
# that lives under plugins/ (by its include path, e.g. "estimators/x.hpp"
# for plugins/estimators/x.hpp, or any path naming plugins/), also inside
# __has_include, or when the host's link closure holds a target defined
# under plugins/.
foreach(var FRAMEWORK_DIR PLUGINS_DIR LINK_CLOSURE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "host_depends_on_sdk_only: -D${var}=... is required")
  endif()
endforeach()

set(offences "")
file(GLOB_RECURSE sources LIST_DIRECTORIES false
  ${FRAMEWORK_DIR}/*.cpp ${FRAMEWORK_DIR}/*.hpp ${FRAMEWORK_DIR}/*.h ${FRAMEWORK_DIR}/*.cc ${FRAMEWORK_DIR}/*.in)
list(LENGTH sources source_count)
if(source_count EQUAL 0)
  message(FATAL_ERROR "host_depends_on_sdk_only: no sources under ${FRAMEWORK_DIR}")
endif()
foreach(source IN LISTS sources)
  file(STRINGS ${source} lines REGEX "(#[ \t]*include|__has_include)")
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "(#[ \t]*include|__has_include)[ \t]*\\(?[ \t]*[\"<]([^\">]+)[\">]")
      continue()
    endif()
    set(header "${CMAKE_MATCH_2}")
    if(header MATCHES "(^|/)plugins/" OR EXISTS "${PLUGINS_DIR}/${header}")
      file(RELATIVE_PATH where ${FRAMEWORK_DIR}/.. ${source})
      list(APPEND offences "${where} includes the plugin header \"${header}\"")
    endif()
  endforeach()
endforeach()

file(STRINGS ${LINK_CLOSURE} closure)
list(LENGTH closure target_count)
if(target_count EQUAL 0)
  message(FATAL_ERROR "host_depends_on_sdk_only: empty link closure in ${LINK_CLOSURE}")
endif()
foreach(entry IN LISTS closure)
  string(REGEX REPLACE "=.*$" "" target "${entry}")
  string(REGEX REPLACE "^[^=]*=" "" dir "${entry}")
  cmake_path(IS_PREFIX PLUGINS_DIR "${dir}" NORMALIZE under_plugins)
  if(under_plugins)
    list(APPEND offences "the host links ${target}, a plugin library (defined in ${dir})")
  endif()
endforeach()

if(offences)
  list(JOIN offences "\n  " text)
  message(FATAL_ERROR "the host must depend on the SDK alone:\n  ${text}")
endif()
message(STATUS "framework: ${source_count} sources include no plugin header; host links ${target_count} in-tree targets, none a plugin")
