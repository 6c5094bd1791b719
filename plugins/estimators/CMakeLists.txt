# Jacobian estimators (the paper's Section III-A and Appendix): one class per
# file in estimators_impl (linked directly by the tests, never by the host:
# `softservo identify` reaches least_squares through softservo::Identifiable),
# exported by one plugin library.
add_library(estimators_impl STATIC
  matrix_param.cpp
  broyden_update.cpp
  broyden_estimator.cpp
  fixed_estimator.cpp
  polynomial_regressor.cpp
  least_squares_fit.cpp
  parameter_file.cpp
  identification_motion.cpp
  noise_estimator.cpp
  initial_matrix.cpp
  initialisation_phase.cpp
  online_estimator.cpp
  rls_estimator.cpp
  sliding_window_estimator.cpp
  ensemble_estimator.cpp
  least_squares_estimator.cpp
  identification_recorder.cpp)
target_include_directories(estimators_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(estimators_impl PUBLIC softservo::sdk PRIVATE tomlplusplus::tomlplusplus)
target_link_libraries(estimators_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_estimators SOURCES plugin.cpp LIBRARIES estimators_impl)
