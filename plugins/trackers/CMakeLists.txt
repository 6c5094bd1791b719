# Vision trackers: the classes in a static library (tests and benchmarks link
# it directly), the plugin module on top.
add_library(trackers_impl STATIC
  blob_detector.cpp
  initial_points.cpp
  assignment.cpp
  lucas_kanade.cpp
  markers.cpp)
target_include_directories(trackers_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trackers_impl PUBLIC softservo::sdk opencv_core opencv_imgproc opencv_video)
target_link_libraries(trackers_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_trackers SOURCES plugin.cpp LIBRARIES trackers_impl)
