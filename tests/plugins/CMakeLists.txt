# Deliberately broken plugin libraries, built beside (not into) the plugin
# directory, to prove that the loader refuses each with its own message and
# survives. Conformance-breaking plugins join them later.
set(SOFTSERVO_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/softservo/test-plugins)
set(SOFTSERVO_TEST_PLUGIN_DIR ${SOFTSERVO_TEST_PLUGIN_DIR} PARENT_SCOPE)

function(softservo_add_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE softservo::sdk)
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${SOFTSERVO_TEST_PLUGIN_DIR} BUILD_RPATH "$ORIGIN/../..")
endfunction()

softservo_add_test_plugin(good_plugin good_plugin.cpp)
# Says when it is loaded: the host loads only the libraries a pipeline uses.
softservo_add_test_plugin(announcing_plugin announcing_plugin.cpp)
softservo_add_test_plugin(crashing_at_exit_plugin crashing_at_exit_plugin.cpp)
# Hangs in a static constructor while SOFTSERVO_TEST_HANG_AT_LOAD is set (the probe's timeout).
softservo_add_test_plugin(hanging_at_load_plugin hanging_at_load_plugin.cpp)
softservo_add_test_plugin(wrong_abi_plugin wrong_abi_plugin.cpp)
softservo_add_test_plugin(wrong_eigen_heap_plugin wrong_eigen_heap_plugin.cpp)
softservo_add_test_plugin(not_a_plugin not_a_plugin.cpp)
softservo_add_test_plugin(throwing_factory_plugin throwing_factory_plugin.cpp)
softservo_add_test_plugin(throwing_list_plugin throwing_list_plugin.cpp)
softservo_add_test_plugin(missing_symbol_plugin missing_symbol_plugin.cpp)
softservo_add_test_plugin(incomplete_descriptor_plugin incomplete_descriptor_plugin.cpp)
# A component of a kind the host has no row for (tests/unit/test_kinds.cpp).
softservo_add_test_plugin(unknown_kind_plugin unknown_kind_plugin.cpp)
# Observers that record or throw (tests/unit/test_observer.cpp).
softservo_add_test_plugin(recording_observer_plugin recording_observer_plugin.cpp)
# An observer that logs through its channel (tests/unit/test_log_channel.cpp).
softservo_add_test_plugin(logging_plugin logging_plugin.cpp)
# Each breaks exactly one conformance check (tests/conformance proves it).
softservo_add_test_plugin(wrong_jacobian_plugin wrong_jacobian_plugin.cpp)
softservo_add_test_plugin(diverging_estimator_plugin diverging_estimator_plugin.cpp)
softservo_add_test_plugin(unlimited_controller_plugin unlimited_controller_plugin.cpp)
softservo_add_test_plugin(unstoppable_robot_plugin unstoppable_robot_plugin.cpp)
softservo_add_test_plugin(incomplete_metadata_plugin incomplete_metadata_plugin.cpp)
# The defects a first conformance kit missed, one each.
set(conformance_bites wrong_jacobian_n3_plugin wrong_jacobian_param_plugin wrong_jacobian_many_points_plugin nan_isotropic_plugin
  unflagged_kink_plugin allocating_feature_plugin poisoned_estimator_plugin endless_exploring_plugin
  throwing_feature_plugin leaky_camera_plugin leaky_feature_plugin allocating_observer_plugin deferred_camera_plugin
  tall_law_bites_plugin tall_estimator_bites_plugin degree_angle_plugin escaping_robot_plugin)
foreach(bite IN LISTS conformance_bites)
  softservo_add_test_plugin(${bite} ${bite}.cpp)
endforeach()
# Robot drivers against the reference fake peer, one per peer check of
# conformance (the sound one and five defects).
softservo_add_test_plugin(peer_robot_plugin peer_robot_plugin.cpp)
# The SDK's example robot driver (sdk/examples/socket_robot), built in tree
# too: tests/conformance checks it against the reference peer.
softservo_add_test_plugin(socket_robot ${PROJECT_SOURCE_DIR}/sdk/examples/socket_robot/socket_robot.cpp)
# A controller timed by the wall clock, one that rescales u without the
# final clamp, an observer that blocks in on_cycle.
set(conformance_bites_new wall_clock_controller_plugin unclamped_controller_plugin slow_observer_plugin)
foreach(bite IN LISTS conformance_bites_new)
  softservo_add_test_plugin(${bite} ${bite}.cpp)
endforeach()
# Kills, aborts or hangs its process mid-run (tests/sweep: failures a study records).
softservo_add_test_plugin(dying_robot_plugin dying_robot_plugin.cpp)
add_custom_target(conformance_test_plugins DEPENDS wrong_jacobian_plugin diverging_estimator_plugin
  unlimited_controller_plugin unstoppable_robot_plugin incomplete_metadata_plugin ${conformance_bites}
  peer_robot_plugin socket_robot ${conformance_bites_new})
add_custom_target(test_plugins DEPENDS good_plugin announcing_plugin crashing_at_exit_plugin wrong_abi_plugin
  wrong_eigen_heap_plugin not_a_plugin throwing_factory_plugin throwing_list_plugin missing_symbol_plugin
  incomplete_descriptor_plugin recording_observer_plugin unknown_kind_plugin logging_plugin)
