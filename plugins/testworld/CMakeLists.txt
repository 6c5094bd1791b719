# The linear test world (after ros2_control's mock hardware): a robot whose x
# integrates the commanded u, and a tracker whose points are an affine image
# of x — so whole pipelines run, fast and exactly, without images.
add_library(testworld_impl STATIC mock_robot.cpp linear_tracker.cpp)
target_link_libraries(testworld_impl PUBLIC softservo::sdk)
target_include_directories(testworld_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(testworld_impl PRIVATE softservo_warnings)
softservo_add_plugin(softservo_testworld SOURCES plugin.cpp LIBRARIES testworld_impl)
