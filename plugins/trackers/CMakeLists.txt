# Outline geometry (arc-length sampling, centre lines): shared by the
# `contour` tracker and the simulator's true outline (plugins/sim), so both
# order an outline the same way.
add_library(outline_geometry STATIC outline_geometry.cpp)
target_include_directories(outline_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(outline_geometry PUBLIC Eigen3::Eigen)
target_link_libraries(outline_geometry PRIVATE softservo_warnings)

# Vision trackers: the classes in a static library (tests and benchmarks link
# it directly), the plugin module on top.
add_library(trackers_impl STATIC
  blob_detector.cpp
  initial_points.cpp
  assignment.cpp
  lucas_kanade.cpp
  markers.cpp
  segmentation.cpp
  iso_contour.cpp
  contour.cpp)
target_include_directories(trackers_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trackers_impl PUBLIC softservo::sdk outline_geometry opencv_core opencv_imgproc opencv_video)
target_link_libraries(trackers_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_trackers SOURCES plugin.cpp LIBRARIES trackers_impl)
