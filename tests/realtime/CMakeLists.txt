# The wall-clock loop (issue 8): timing statistics, the triple buffer, batched
# log.csv writes and what a SIGKILL leaves of them, and the
# no-allocation-in-the-cycle proof (its own binary: it replaces operator new).
softservo_add_test(realtime_tests
  SOURCES test_realtime.cpp test_log_batching.cpp
  LIBRARIES softservo_framework nlohmann_json::nlohmann_json
  LABELS realtime TIMEOUT 120)
add_dependencies(realtime_tests softservo_testworld softservo_features softservo_estimators softservo_controllers)

softservo_add_test(realtime_alloc_tests
  SOURCES test_allocations.cpp
  LIBRARIES softservo_framework
  LABELS realtime TIMEOUT 120)
add_dependencies(realtime_alloc_tests softservo_testworld softservo_features softservo_estimators softservo_controllers)
