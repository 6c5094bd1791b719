softservo_add_test(host_unit_tests
  SOURCES convergence_test.cpp deferred_pixels_test.cpp observer_test.cpp suggest_test.cpp params_test.cpp settings_test.cpp whole_settings_test.cpp loader_test.cpp config_test.cpp loop_test.cpp cli_test.cpp report_test.cpp output_dir_test.cpp kinds_test.cpp input_files_test.cpp
  LIBRARIES softservo_framework
  LABELS unit)
target_compile_definitions(host_unit_tests PRIVATE SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
add_dependencies(host_unit_tests test_plugins conformance_test_plugins softservo softservo_testworld softservo_media)

# The SDK's CSV reader and child-process helper, on their own (they link the
# SDK alone, as a plugin does).
softservo_add_test(csv_reader_tests SOURCES csv_reader_test.cpp LIBRARIES softservo::sdk LABELS unit)
softservo_add_test(child_process_tests SOURCES child_process_test.cpp LIBRARIES softservo::sdk LABELS unit)
# The wrapped difference of angle coordinates (softservo/angles.hpp), as a plugin sees it.
softservo_add_test(angles_tests SOURCES angles_test.cpp LIBRARIES softservo::sdk LABELS unit)
# log.csv's table of columns, against the contract and a real run.
softservo_add_test(log_schema_tests SOURCES log_schema_test.cpp LIBRARIES softservo_framework LABELS unit)
add_dependencies(log_schema_tests test_plugins softservo_testworld)
# The log channel: messages, threshold, queue, and no heap call from a loop
# call (its own binary: the allocation counter interposes malloc, which a
# sanitized build cannot).
if(NOT SOFTSERVO_SANITIZE)
  softservo_add_test(log_channel_tests
    SOURCES log_channel_test.cpp
    LIBRARIES softservo_framework softservo_alloc_counter
    LABELS unit)
  target_compile_definitions(log_channel_tests PRIVATE SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
  add_dependencies(log_channel_tests test_plugins softservo softservo_testworld softservo_features
    softservo_estimators softservo_controllers)
endif()
