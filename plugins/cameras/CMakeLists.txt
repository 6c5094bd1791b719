# Cameras: the classes in a static library (tests link it directly), the
# plugin module on top.
add_library(cameras_impl STATIC
  video_camera.cpp
  device_camera.cpp)
target_include_directories(cameras_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cameras_impl PUBLIC softservo::sdk opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  Threads::Threads)
target_link_libraries(cameras_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_cameras SOURCES plugin.cpp LIBRARIES cameras_impl)
