# The paper's methods: features, estimators, control laws, baselines.
softservo_add_test(methods_features SOURCES test_features.cpp LIBRARIES features_impl TIMEOUT 60)
softservo_add_test(methods_contour_features SOURCES test_contour_features.cpp LIBRARIES features_impl TIMEOUT 60)
softservo_add_test(methods_broyden SOURCES test_broyden.cpp LIBRARIES estimators_impl TIMEOUT 60)
softservo_add_test(methods_robust_solver SOURCES test_robust_solver.cpp LIBRARIES softservo::sdk TIMEOUT 60)
softservo_add_test(methods_passivity SOURCES test_passivity_loop.cpp LIBRARIES controllers_impl TIMEOUT 60)
softservo_add_test(methods_camera_roll SOURCES test_camera_roll.cpp LIBRARIES controllers_impl estimators_impl TIMEOUT 60)
softservo_add_test(methods_online_estimators SOURCES test_online_estimators.cpp LIBRARIES estimators_impl TIMEOUT 60)
softservo_add_test(methods_least_squares SOURCES test_least_squares.cpp LIBRARIES estimators_impl TIMEOUT 60)
softservo_add_test(methods_more_values_than_axes SOURCES test_more_values_than_axes.cpp
                   LIBRARIES controllers_impl estimators_impl TIMEOUT 120)
softservo_add_test(methods_params SOURCES test_param_declarations.cpp
  LIBRARIES features_impl estimators_impl controllers_impl TIMEOUT 60)
# `softservo identify` through the host's loop (needs the host library and the
# plugins the pipeline names)
if(TARGET softservo_framework AND TARGET softservo_testworld)
  softservo_add_test(methods_identify SOURCES test_identify_command.cpp
    LIBRARIES softservo_framework estimators_impl TIMEOUT 120)
  add_dependencies(methods_identify softservo_features softservo_estimators softservo_controllers softservo_testworld)
  softservo_add_test(methods_more_values_host SOURCES test_more_values_host.cpp
    LIBRARIES softservo_framework nlohmann_json::nlohmann_json TIMEOUT 300)
  add_dependencies(methods_more_values_host softservo_features softservo_estimators softservo_controllers
    softservo_testworld)
endif()
# It counts allocations by interposing malloc itself, which a sanitizer
# owns in a sanitized build: there the count is the normal build's job.
if(NOT SOFTSERVO_SANITIZER_OWNS_MALLOC)
  softservo_add_test(methods_no_allocation SOURCES test_no_allocation.cpp
    LIBRARIES features_impl estimators_impl controllers_impl TIMEOUT 60)
endif()
