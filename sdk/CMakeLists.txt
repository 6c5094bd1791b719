# The SDK: the public headers plugin authors include, and the small shared
# library that anchors the interfaces' vtables and holds the parameter checks.
add_library(softservo_sdk SHARED
  src/interfaces.cpp
  src/interrupt.cpp
  src/csv.cpp
  src/process.cpp
  src/params.cpp
  src/log.cpp
  src/lowpass_filter.cpp
  src/linalg.cpp
  src/robust_solver.cpp
  src/pivoted_lu.cpp
  src/norm_bounds.cpp)
add_library(softservo::sdk ALIAS softservo_sdk)
target_include_directories(softservo_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(softservo_sdk PUBLIC Eigen3::Eigen opencv_core)
# Plugins are built as C++20 (the plugin guide's requirement): the
# installed softservo::sdk carries cxx_std_20 to every target that links it,
# so an out-of-tree plugin needs no CMAKE_CXX_STANDARD of its own. In this
# tree CMAKE_CXX_STANDARD says 20 already, and the ROS 1 family's own
# translation units stay C++17 (its generated message headers do not build
# as C++20; the SDK headers are valid C++17).
target_compile_features(softservo_sdk PRIVATE cxx_std_20)
set_property(TARGET softservo_sdk APPEND PROPERTY INTERFACE_COMPILE_FEATURES $<INSTALL_INTERFACE:cxx_std_20>)
target_link_libraries(softservo_sdk PRIVATE softservo_warnings)
# A sanitized SDK needs sanitized plugins: they share its sanitizer runtime,
# and AddressSanitizer changes Eigen's heap ABI (the host refuses a plugin
# whose Eigen allocates differently). Out-of-tree plugins get the flags from
# the installed softservo::sdk target.
if(SOFTSERVO_SANITIZE)
  target_compile_options(softservo_sdk INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(softservo_sdk INTERFACE -fsanitize=address,undefined)
endif()
if(SOFTSERVO_TSAN)
  target_compile_options(softservo_sdk INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(softservo_sdk INTERFACE -fsanitize=thread)
endif()
# The SONAME carries the ABI major (libsoftservo-sdk.so.1): a plugin built
# for another ABI cannot bind to this library by accident, the same rule the
# descriptor check enforces (softservo/version.hpp).
set_target_properties(softservo_sdk PROPERTIES OUTPUT_NAME softservo-sdk
  VERSION ${PROJECT_VERSION} SOVERSION ${SOFTSERVO_ABI_MAJOR})

# The conformance kit the host runs with `softservo conformance`.
add_subdirectory(conformance)

# Installed as softservo::sdk, with the public headers.
include(GNUInstallDirs)
set_target_properties(softservo_sdk PROPERTIES EXPORT_NAME sdk)
install(TARGETS softservo_sdk EXPORT softservoTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk NAMELINK_COMPONENT sdk)
install(DIRECTORY include/softservo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
