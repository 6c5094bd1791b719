# The host: plugin loading, configuration, the loop, run outputs and the CLI.
# Everything but main() is a static library so tests can drive it directly.
file(GLOB_RECURSE framework_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER framework_sources EXCLUDE REGEX ".*/cli/main\\.cpp$")
list(FILTER framework_sources EXCLUDE REGEX ".*/api/library\\.cpp$")  # the shared library's own, below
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
# The library's API (include/softservo/host.hpp) is for the host's own
# sources and for the users of softservo_host below, not for the tests.
target_include_directories(softservo_framework PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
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

# libsoftservo-host: the whole host as one shared library, whose API is
# softservo/host.hpp (include/; docs/architecture.md §9). The program, the
# Python package and programs of others link it; the tests link the static
# library above, whose internals they drive. The SONAME carries the host
# ABI (SOFTSERVO_HOST_ABI in host.hpp), apart from the plugins' ABI.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/softservo/host.hpp host_abi_line REGEX "^#define SOFTSERVO_HOST_ABI ")
string(REGEX REPLACE "^#define SOFTSERVO_HOST_ABI ([0-9]+).*" "\\1" SOFTSERVO_HOST_ABI "${host_abi_line}")
add_library(softservo_host SHARED src/api/library.cpp)
add_library(softservo::host ALIAS softservo_host)
target_link_libraries(softservo_host PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,softservo_framework>")
target_link_libraries(softservo_host PUBLIC softservo::sdk PRIVATE softservo_warnings)
target_include_directories(softservo_host PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(softservo_host INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(softservo_host PROPERTIES OUTPUT_NAME softservo-host EXPORT_NAME host LINKER_LANGUAGE CXX
  VERSION ${PROJECT_VERSION} SOVERSION ${SOFTSERVO_HOST_ABI} BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")

# The program: its commands over libsoftservo-host (cli/, compiled into the
# library; main() only parses the command line).
add_executable(softservo src/cli/main.cpp)
target_link_libraries(softservo PRIVATE softservo_host CLI11::CLI11)
target_include_directories(softservo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(softservo PRIVATE softservo_warnings)
set_target_properties(softservo PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../lib")

include(GNUInstallDirs)
# softservo.1 from the program's --help (help2man), through a stand-in that
# adds every command's help; and the bash completion. Both installed.
find_program(HELP2MAN_PROGRAM help2man)
if(HELP2MAN_PROGRAM)
  set(man_dir ${PROJECT_BINARY_DIR}/man)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS man/softservo-help.sh.in)
  file(READ man/softservo-help.sh.in help_stand_in)
  string(REPLACE "@PROGRAM@" "$<TARGET_FILE:softservo>" help_stand_in "${help_stand_in}")
  file(GENERATE OUTPUT ${man_dir}/bin/softservo CONTENT "${help_stand_in}"
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  add_custom_command(OUTPUT ${man_dir}/softservo.1
    COMMAND ${HELP2MAN_PROGRAM} --no-info --section=1 --source=softservo
            "--name=model-free visually servoed deformation control of elastic objects"
            --output=${man_dir}/softservo.1 ${man_dir}/bin/softservo
    DEPENDS softservo ${man_dir}/bin/softservo ${CMAKE_CURRENT_SOURCE_DIR}/man/softservo-help.sh.in
    COMMENT "Writing softservo.1 from --help" VERBATIM)
  add_custom_target(softservo_man ALL DEPENDS ${man_dir}/softservo.1)
  install(FILES ${man_dir}/softservo.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT doc)
else()
  message(STATUS "help2man not found: no softservo.1 (scripts/install-deps.sh installs it)")
endif()
install(FILES completion/softservo DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT host)

# The installed host finds libsoftservo-sdk in ../lib and its plugins in
# ../lib/softservo/plugins; exported as softservo::softservo so an installed
# package can run conformance tests with it.
install(TARGETS softservo EXPORT softservoTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT host)
install(TARGETS softservo_host EXPORT softservoTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT host NAMELINK_COMPONENT host)
install(FILES include/softservo/host.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softservo COMPONENT host)
