# cmake -DSOURCE_DIR=... -DFRAMEWORK_DIR=... -P one_observer_concept.cmake
#
# One observer concept, one way to load code: fails (one line per offence)
# when a source of the tree still names the host's old observer interface
# (CycleObserver) or the media module it was bridged to (media_module,
# softservo_media_entry_points, libsoftservo-media), or when a framework
# source outside framework/src/plugin/ loads a shared library (dlopen,
# dlsym, <dlfcn.h>, Boost.DLL): every library the host loads is a plugin,
# found, checked and loaded by the registry. The checks of this folder are
# the one place allowed to spell those names.
cmake_policy(SET CMP0007 NEW)
foreach(var SOURCE_DIR FRAMEWORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "one_observer_concept: -D${var}=... is required")
  endif()
endforeach()

set(loader_dir ${FRAMEWORK_DIR}/src/plugin)
set(offences "")
set(patterns "")
foreach(area framework sdk plugins tests tools bench)
  foreach(ext cpp hpp h cc in cmake sh txt)
    list(APPEND patterns ${SOURCE_DIR}/${area}/*.${ext})
  endforeach()
endforeach()
file(GLOB_RECURSE sources LIST_DIRECTORIES false ${patterns})
list(FILTER sources EXCLUDE REGEX "/tests/architecture/")
list(LENGTH sources source_count)
if(source_count EQUAL 0)
  message(FATAL_ERROR "one_observer_concept: no sources under ${SOURCE_DIR}")
endif()

foreach(source IN LISTS sources)
  file(RELATIVE_PATH where ${SOURCE_DIR} ${source})
  file(STRINGS ${source} lines REGEX "CycleObserver|media_module|softservo_media_entry_points|libsoftservo-media")
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    list(APPEND offences "${where} names the removed second observer path: ${line}")
  endforeach()
  cmake_path(IS_PREFIX FRAMEWORK_DIR "${source}" NORMALIZE in_framework)
  cmake_path(IS_PREFIX loader_dir "${source}" NORMALIZE in_loader)
  if(in_framework AND NOT in_loader)
    file(STRINGS ${source} loads REGEX "dlopen|dlsym|dlfcn\\.h|boost/dll|boost::dll")
    foreach(line IN LISTS loads)
      string(STRIP "${line}" line)
      list(APPEND offences "${where} loads a library outside the plugin registry: ${line}")
    endforeach()
  endif()
endforeach()

if(offences)
  list(JOIN offences "\n  " text)
  message(FATAL_ERROR "one observer concept, one loader:\n  ${text}")
endif()
message(STATUS "${source_count} sources: no CycleObserver, no media module; only framework/src/plugin loads libraries")
