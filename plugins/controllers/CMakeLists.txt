# Velocity control laws (the paper's Section III-B/C and its baselines): one
# class per file in controllers_impl (linked directly by the tests), exported
# by one plugin library.
add_library(controllers_impl STATIC
  law_params.cpp
  velocity_limit.cpp
  robust_inverse.cpp
  saturated_potential.cpp
  passivity_params.cpp
  passivity_law.cpp
  static_law.cpp
  ibvs_controller.cpp
  lattice_model.cpp
  hirai_wada_controller.cpp)
target_include_directories(controllers_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(controllers_impl PUBLIC softservo::sdk)
target_link_libraries(controllers_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_controllers SOURCES plugin.cpp LIBRARIES controllers_impl)
