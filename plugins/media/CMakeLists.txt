# The media observers: the classes in a static library (tests link it
# directly), the plugin module on top. The only target of the tree that links
# OpenCV's imgcodecs, videoio and highgui besides the cameras and the tests:
# the host loads it only for a pipeline that names one of its components.

# media.display tries the X connection before Qt does (display_server.hpp).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SOFTSERVO_XCB QUIET IMPORTED_TARGET xcb)
endif()
if(NOT SOFTSERVO_XCB_FOUND)
  message(FATAL_ERROR "plugins/media needs libxcb. Install it with:\n    apt-get install libxcb1-dev\n"
                      "(or run scripts/install-deps.sh, which installs everything softservo needs)")
endif()

add_library(media_impl STATIC
  display_observer.cpp
  display_server.cpp
  frame_recorder.cpp
  gui_thread.cpp
  output_path.cpp
  picture_writer.cpp
  record_observer.cpp
  snapshot_observer.cpp
  video_format.cpp
  video_observer.cpp)
target_include_directories(media_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(media_impl PUBLIC softservo::sdk opencv_core opencv_imgcodecs opencv_videoio opencv_highgui
  Threads::Threads PRIVATE PkgConfig::SOFTSERVO_XCB)
target_link_libraries(media_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_media SOURCES plugin.cpp LIBRARIES media_impl)
