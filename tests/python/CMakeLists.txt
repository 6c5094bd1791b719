# The Python package's tests (pytest, label `python`), one ctest per file so
# that ctest -j runs them side by side; the quickstart notebook executed;
# and the host library, the Python package, the completion and the man page
# from an installed prefix (host_install_test.sh).
set(python_env
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  SOFTSERVO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  # The plugin scan's cache in the build tree, not the user's home.
  XDG_CACHE_HOME=${PROJECT_BINARY_DIR}/tests/python/cache
  MPLBACKEND=Agg
  # The notebook's kernel would warn about frozen modules on every start.
  PYDEVD_DISABLE_FILE_VALIDATION=1
  PYTHONDONTWRITEBYTECODE=1)
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test IN LISTS python_tests)
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${CMAKE_COMMAND} -E env ${python_env}
            ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR} ${test}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300)
endforeach()

add_test(NAME host_install_test
  COMMAND ${CMAKE_COMMAND} -E env CMAKE=${CMAKE_COMMAND} CMAKE_GENERATOR=${CMAKE_GENERATOR} PYTHON=${Python_EXECUTABLE}
          sh ${CMAKE_CURRENT_SOURCE_DIR}/host_install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(host_install_test PROPERTIES LABELS "python;install" TIMEOUT 300)
