# The one version of softservo lives in sdk/include/softservo/version.hpp
# (SOFTSERVO_SDK_VERSION, SOFTSERVO_ABI_MAJOR, SOFTSERVO_API_MINOR): the
# plugins compile it into their descriptors, and CMake reads it from there
# before project(), so the project, the package version and the shared
# libraries' names can never disagree with what the host checks at load time.
#
# Sets SOFTSERVO_VERSION (x.y.z), SOFTSERVO_ABI_MAJOR and SOFTSERVO_API_MINOR.
file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/../sdk/include/softservo/version.hpp softservo_version_lines
  REGEX "^#define SOFTSERVO_(SDK_VERSION|ABI_MAJOR|API_MINOR) ")
foreach(line IN LISTS softservo_version_lines)
  if(line MATCHES "^#define SOFTSERVO_SDK_VERSION \"([0-9]+\\.[0-9]+\\.[0-9]+)\"")
    set(SOFTSERVO_VERSION ${CMAKE_MATCH_1})
  elseif(line MATCHES "^#define SOFTSERVO_ABI_MAJOR ([0-9]+)")
    set(SOFTSERVO_ABI_MAJOR ${CMAKE_MATCH_1})
  elseif(line MATCHES "^#define SOFTSERVO_API_MINOR ([0-9]+)")
    set(SOFTSERVO_API_MINOR ${CMAKE_MATCH_1})
  endif()
endforeach()
if(NOT SOFTSERVO_VERSION OR NOT DEFINED SOFTSERVO_ABI_MAJOR OR NOT DEFINED SOFTSERVO_API_MINOR)
  message(FATAL_ERROR "cmake/Version.cmake: could not read the version from sdk/include/softservo/version.hpp")
endif()
