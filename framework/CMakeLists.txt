# The host: plugin loading, configuration, the loop, run outputs and the CLI.
# Everything but main() is a static library so tests can drive it directly.
file(GLOB_RECURSE framework_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER framework_sources EXCLUDE REGEX ".*/cli/main\\.cpp$")
# The new-plugin skeletons are templates, not host code: embedded below.
list(FILTER framework_sources EXCLUDE REGEX ".*/scaffold/templates/.*")
add_library(softservo_framework STATIC ${framework_sources})

# The skeletons `softservo new-plugin` writes (src/scaffold/templates/, real
# files with @NAME@ placeholders), compiled into the host as byte arrays, so
# the installed host needs no data files.
set(scaffold_dir ${CMAKE_CURRENT_SOURCE_DIR}/src/scaffold/templates)
file(GLOB_RECURSE scaffold_templates CONFIGURE_DEPENDS LIST_DIRECTORIES false ${scaffold_dir}/*)
set(scaffold_embedded ${CMAKE_CURRENT_BINARY_DIR}/scaffold_templates.cpp)
add_custom_command(OUTPUT ${scaffold_embedded}
  COMMAND ${CMAKE_COMMAND} -DDIR=${scaffold_dir} -DOUTPUT=${scaffold_embedded}
          -DNAMESPACE=softservo::host::scaffold -DHEADER=scaffold/embedded_files.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${scaffold_templates} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the new-plugin skeletons"
  VERBATIM)
target_sources(softservo_framework PRIVATE ${scaffold_embedded})
target_include_directories(softservo_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# OpenCV's core and imgproc only (the overlay is drawn here): imgcodecs,
# videoio and highgui (~240 libraries) live in the media plugin library
# (plugins/media), which the host loads only for a pipeline that uses it.
target_link_libraries(softservo_framework PUBLIC softservo::sdk
  PRIVATE softservo_conformance tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11 Boost::headers
  ${CMAKE_DL_LIBS} Threads::Threads opencv_imgproc)
target_link_libraries(softservo_framework PRIVATE softservo_warnings)

# Only the registry needs the build tree's plugin directory; keeping this
# absolute path off every other file lets ccache share them between checkouts.
set_source_files_properties(src/plugin/registry.cpp PROPERTIES
  COMPILE_DEFINITIONS "SOFTSERVO_BUILD_PLUGIN_DIR=\"${SOFTSERVO_PLUGIN_OUTPUT_DIR}\"")

add_executable(softservo src/cli/main.cpp)
target_link_libraries(softservo PRIVATE softservo_framework)
target_link_libraries(softservo PRIVATE softservo_warnings)
set_target_properties(softservo PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../lib")

# The installed host finds libsoftservo-sdk in ../lib and its plugins in
# ../lib/softservo/plugins; exported as softservo::softservo so an installed
# package can run conformance tests with it.
include(GNUInstallDirs)
install(TARGETS softservo EXPORT softservoTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT host)
