# Installs the CMake package: `cmake --install build --prefix P` gives
# P/lib/cmake/softservo/{softservoConfig,softservoConfigVersion,softservoTargets,softservoPlugin}.cmake,
# so plugin authors write find_package(softservo). The targets themselves
# (SDK library, headers, host, plugins) install from their own folders.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SOFTSERVO_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/softservo)
install(EXPORT softservoTargets NAMESPACE softservo:: DESTINATION ${SOFTSERVO_CMAKE_INSTALL_DIR} COMPONENT sdk)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/softservoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/softservoConfig.cmake
  INSTALL_DESTINATION ${SOFTSERVO_CMAKE_INSTALL_DIR}
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a plugin built for 0.1 needs a 0.y host with y >= 1 (SameMajorVersion);
# the ABI major in the plugin descriptor is checked again at load time.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/softservoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/cmake/softservoConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/softservoConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/sdk/cmake/softservoPlugin.cmake
  DESTINATION ${SOFTSERVO_CMAKE_INSTALL_DIR} COMPONENT sdk)

# The documentation and the example plugin, so an installed prefix is enough
# to start: the guides under share/doc/softservo/ (the plugin guide first),
# the polygon_area and socket_robot examples' sources under share/softservo/examples/.
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
file(GLOB softservo_guides ${PROJECT_SOURCE_DIR}/docs/*.md)
list(FILTER softservo_guides EXCLUDE REGEX ".*\\.in\\.md$")  # templates the experiments script fills
install(FILES ${softservo_guides} DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/figures DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/examples/polygon_area ${PROJECT_SOURCE_DIR}/sdk/examples/socket_robot
  DESTINATION ${CMAKE_INSTALL_DATADIR}/softservo/examples COMPONENT sdk)
