# softservo_add_plugin(NAME SOURCES src... [LIBRARIES lib...] [INSTALL | NO_INSTALL])
#
# Builds a softservo plugin library: a MODULE library linked to the SDK, with
# hidden visibility (only the descriptor and the component list are exported,
# see softservo/plugin.hpp), no "lib" prefix, and written where the host
# looks for plugins (SOFTSERVO_PLUGIN_OUTPUT_DIR when set, else the current
# binary directory).
#
# INSTALL installs it into <prefix>/lib/softservo/plugins, where an installed
# host finds it without --plugin-path; the default is the variable
# SOFTSERVO_INSTALL_PLUGINS (ON inside the softservo tree, unset for
# out-of-tree users, who install their plugin where they like).
#
# softservo_add_conformance_test(NAME [TARGET target] [PEER "CMD ..."] [SET key=value...]
#                                [UNTESTED_OK component...] [KNOWN_FAILURES component:check...])
#
# Registers `softservo conformance <the library of NAME>` with CTest as test
# conformance.NAME: it fails when any check fails, and when a component goes
# untested — every check of its kind skipped (a robot driver without its
# peer) — unless it is named in UNTESTED_OK. PEER is the robot drivers' peer
# command line (`conformance --peer`), e.g.
#   PEER "softservo-robot-server --socket {dir}/robot.sock --report"
# SET passes `conformance --set key=value` (the driver's socket, say).
# (see the plugin guide).
#
# Every plugin target is recorded in the global property SOFTSERVO_PLUGINS.
function(softservo_add_plugin name)
  cmake_parse_arguments(ARG "INSTALL;NO_INSTALL" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE softservo::sdk ${ARG_LIBRARIES})
  # Inside the softservo tree its one warning set (cmake/Warnings.cmake);
  # out of tree, the same flags, which the author's own options may extend.
  if(TARGET softservo_warnings)
    target_link_libraries(${name} PRIVATE softservo_warnings)
  else()
    target_compile_options(${name} PRIVATE -Wall -Wextra)
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(SOFTSERVO_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SOFTSERVO_PLUGIN_OUTPUT_DIR})
  endif()
  # Installed (and in the build tree) the SDK library sits two levels up
  # (lib/softservo/plugins -> lib/). Out of tree, also the SDK's own
  # directory, so a plugin installed elsewhere still finds it.
  set(rpath "$ORIGIN/../..")
  if(SOFTSERVO_LIBRARY_DIR)
    list(APPEND rpath "${SOFTSERVO_LIBRARY_DIR}")
  endif()
  set_target_properties(${name} PROPERTIES BUILD_RPATH "${rpath}" INSTALL_RPATH "${rpath}")
  set(install_it ${SOFTSERVO_INSTALL_PLUGINS})
  if(ARG_INSTALL)
    set(install_it ON)
  elseif(ARG_NO_INSTALL)
    set(install_it OFF)
  endif()
  if(install_it)
    include(GNUInstallDirs)
    install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/softservo/plugins COMPONENT plugins)
  endif()
  set_property(GLOBAL APPEND PROPERTY SOFTSERVO_PLUGINS ${name})
endfunction()

function(softservo_add_conformance_test name)
  cmake_parse_arguments(ARG "" "TARGET;PEER" "KNOWN_FAILURES;UNTESTED_OK;SET" ${ARGN})
  if(NOT ARG_TARGET)
    set(ARG_TARGET ${name})
  endif()
  # The host: imported from the installed package, or built in this tree.
  if(TARGET softservo::softservo)
    set(host softservo::softservo)
  elseif(TARGET softservo)
    set(host softservo)
  else()
    message(FATAL_ERROR "softservo_add_conformance_test: no softservo host program (find_package(softservo) first)")
  endif()
  set(known)
  foreach(k IN LISTS ARG_KNOWN_FAILURES)
    list(APPEND known --known-failure ${k})
  endforeach()
  foreach(s IN LISTS ARG_SET)
    list(APPEND known --set ${s})
  endforeach()
  foreach(u IN LISTS ARG_UNTESTED_OK)
    list(APPEND known --untested-ok ${u})
  endforeach()
  if(ARG_PEER)
    # The reference peer by its name: the installed (or in-tree) program,
    # whatever PATH the test runs with.
    set(peer "${ARG_PEER}")
    foreach(server softservo::robot-server softservo-robot-server)
      if(TARGET ${server} AND peer MATCHES "^softservo-robot-server( |$)")
        string(REGEX REPLACE "^softservo-robot-server" "$<TARGET_FILE:${server}>" peer "${peer}")
        break()
      endif()
    endforeach()
    list(APPEND known --peer "${peer}")
  endif()
  add_test(NAME conformance.${name} COMMAND $<TARGET_FILE:${host}> conformance $<TARGET_FILE:${ARG_TARGET}> ${known})
  set_tests_properties(conformance.${name} PROPERTIES LABELS conformance TIMEOUT 300)
endfunction()
