# The wall-clock loop: timing statistics, the triple buffer, batched log.csv
# writes and what a SIGKILL leaves of them, and the no-allocation-in-the-cycle
# proof (its own binary: it interposes malloc). realtime_tests runs the
# acquisition thread and the log's writer thread: label `threads`
# (scripts/test-tsan.sh).
softservo_add_test(realtime_tests
  SOURCES test_realtime.cpp test_log_batching.cpp
  LIBRARIES softservo_framework nlohmann_json::nlohmann_json
  LABELS realtime threads TIMEOUT 120)
add_dependencies(realtime_tests softservo_testworld softservo_features softservo_estimators softservo_controllers)

# The counter interposes malloc, which a sanitizer (ASan, TSan) owns in a
# sanitized build: there the count is the normal build's job.
if(NOT SOFTSERVO_SANITIZER_OWNS_MALLOC)
  softservo_add_test(realtime_alloc_tests
    SOURCES test_allocations.cpp
    LIBRARIES softservo_framework softservo_alloc_counter
    LABELS realtime TIMEOUT 120)
  add_dependencies(realtime_alloc_tests softservo_testworld softservo_features softservo_estimators
    softservo_controllers)
endif()
