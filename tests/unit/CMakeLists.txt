softservo_add_test(host_unit_tests
  SOURCES test_convergence.cpp test_progress_monitor.cpp test_deferred_pixels.cpp test_observer.cpp test_suggest.cpp test_params.cpp test_settings.cpp test_whole_settings.cpp test_loader.cpp test_config.cpp test_loop.cpp test_cli.cpp test_report.cpp test_output_dir.cpp test_kinds.cpp test_input_files.cpp test_gnuplot.cpp
  LIBRARIES softservo_framework
  LABELS unit)
target_compile_definitions(host_unit_tests PRIVATE SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
add_dependencies(host_unit_tests test_plugins conformance_test_plugins softservo softservo_testworld softservo_media)

# The SDK's CSV reader and child-process helper, on their own (they link the
# SDK alone, as a plugin does).
softservo_add_test(csv_reader_tests SOURCES test_csv_reader.cpp LIBRARIES softservo::sdk LABELS unit)
softservo_add_test(child_process_tests SOURCES test_child_process.cpp LIBRARIES softservo::sdk LABELS unit)
# The wrapped difference of angle coordinates (softservo/angles.hpp), as a plugin sees it.
softservo_add_test(angles_tests SOURCES test_angles.cpp LIBRARIES softservo::sdk LABELS unit)
# log.csv's table of columns, against the contract and a real run.
softservo_add_test(log_schema_tests SOURCES test_log_schema.cpp LIBRARIES softservo_framework LABELS unit)
add_dependencies(log_schema_tests test_plugins softservo_testworld)
# The log channel: messages, threshold, queue, and no heap call from a loop
# call (its own binary: the allocation counter interposes malloc, which a
# sanitized build cannot).
if(NOT SOFTSERVO_SANITIZE)
  softservo_add_test(log_channel_tests
    SOURCES test_log_channel.cpp
    LIBRARIES softservo_framework softservo_alloc_counter
    LABELS unit)
  target_compile_definitions(log_channel_tests PRIVATE SOFTSERVO_TEST_PLUGIN_DIR="${SOFTSERVO_TEST_PLUGIN_DIR}")
  add_dependencies(log_channel_tests test_plugins softservo softservo_testworld softservo_features
    softservo_estimators softservo_controllers)
endif()
