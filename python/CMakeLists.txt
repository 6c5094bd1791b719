# The Python package softservo (docs/python.md): the pure-Python package
# (softservo/) and its extension _softservo on pybind11, linked to
# libsoftservo-host. Built in this build tree like everything else, into
# build/python/softservo, so that `PYTHONPATH=build/python python3 -c
# "import softservo"` works without installing; installed by cmake --install
# into <prefix>/${SOFTSERVO_PYTHON_INSTALL_DIR}/softservo.

# Debian's interpreter, whose numpy, pandas and pytest the packages provide
# (a pyenv or venv python3 found first on PATH has none of them).
# Cached, so that the tests (tests/python) run the same interpreter.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the interpreter the Python package is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
softservo_require(pybind11 pybind11-dev CONFIG)

set(SOFTSERVO_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
  "where cmake --install puts the softservo package, relative to the prefix")
set(package_dir ${PROJECT_BINARY_DIR}/python/softservo)

pybind11_add_module(softservo_python MODULE NO_EXTRAS src/module.cpp src/interruptible_run.cpp)
target_link_libraries(softservo_python PRIVATE softservo_host softservo_warnings)
# The extension finds libsoftservo-host in lib/: build/python/softservo ->
# build/lib; <prefix>/<python dir>/softservo -> <prefix>/lib.
file(RELATIVE_PATH to_libdir ${CMAKE_INSTALL_PREFIX}/${SOFTSERVO_PYTHON_INSTALL_DIR}/softservo
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(softservo_python PROPERTIES OUTPUT_NAME _softservo LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  BUILD_RPATH "$ORIGIN/../../lib" INSTALL_RPATH "$ORIGIN/${to_libdir}" CXX_VISIBILITY_PRESET hidden)

# The package's Python files beside the extension, copied when they change.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/softservo/*.py)
set(package_copies "")
foreach(src IN LISTS package_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${package_dir}/${name}
    DEPENDS ${src} VERBATIM)
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(softservo_python_package ALL DEPENDS ${package_copies})
add_dependencies(softservo_python softservo_python_package softservo)

install(TARGETS softservo_python LIBRARY DESTINATION ${SOFTSERVO_PYTHON_INSTALL_DIR}/softservo COMPONENT python)
install(FILES ${package_sources} DESTINATION ${SOFTSERVO_PYTHON_INSTALL_DIR}/softservo COMPONENT python)
