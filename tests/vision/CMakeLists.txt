# Vision tests: trackers, cameras, recording and replay, the point filter.
# They link the plugin families' static libraries directly (the frame
# recorder is media_impl's) and compile the framework class they test (the
# point filter) from source, so they do not wait for the rest of the host.
add_library(vision_test_support STATIC vision_support.cpp)
target_include_directories(vision_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vision_test_support PUBLIC softservo::sdk opencv_core opencv_imgproc)

set(framework_run ${PROJECT_SOURCE_DIR}/framework/src/run)

softservo_add_test(vision_trackers
  SOURCES test_sponge.cpp test_subpixel.cpp test_detector.cpp
  LIBRARIES trackers_impl vision_test_support opencv_imgcodecs
  LABELS vision)

softservo_add_test(vision_cameras
  SOURCES test_replay.cpp
  LIBRARIES cameras_impl media_impl trackers_impl vision_test_support opencv_imgcodecs opencv_videoio
  LABELS vision)

# The media observers: their picture writer directly, and whole runs with
# --video, --snapshot, --record through the host.
if(TARGET softservo AND TARGET softservo_sim)
  softservo_add_test(vision_media SOURCES test_media.cpp LIBRARIES media_impl LABELS vision integration TIMEOUT 300)
  add_dependencies(vision_media softservo softservo_media softservo_sim softservo_features softservo_estimators
    softservo_controllers softservo_trackers softservo_cameras)
endif()

softservo_add_test(vision_point_filter
  SOURCES test_point_filter.cpp ${framework_run}/point_filter.cpp
  LIBRARIES softservo::sdk
  LABELS vision)
target_include_directories(vision_point_filter PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)

# The same checks on the simulator's renders, once its library exists.
if(TARGET sim_impl)
  softservo_add_test(vision_sim_footage
    SOURCES test_sim_footage.cpp
    LIBRARIES trackers_impl sim_impl vision_test_support opencv_imgcodecs
    LABELS vision)
endif()

softservo_add_test(vision_plugins
  SOURCES test_plugins.cpp
  LIBRARIES vision_test_support ${CMAKE_DL_LIBS}
  LABELS vision)
add_dependencies(vision_plugins softservo_trackers softservo_cameras)

# The whole vision loop through the host, once the host and the sim exist: a
# long test (a whole rendered-and-tracked task).
if(TARGET softservo AND TARGET softservo_sim AND TARGET softservo_features AND TARGET softservo_estimators
   AND TARGET softservo_controllers AND SOFTSERVO_BUILD_LONG_TESTS)
  softservo_add_test(vision_loop SOURCES test_vision_loop.cpp LABELS vision integration TIMEOUT 600 LONG)
  add_dependencies(vision_loop softservo softservo_sim softservo_features softservo_estimators
    softservo_controllers softservo_trackers softservo_cameras)
endif()

# Click-to-pick initial points (`run --pick`) with a scripted window, through
# the host's pipeline and the simulator.
if(TARGET softservo_framework AND TARGET softservo_sim)
  softservo_add_test(vision_pick SOURCES test_pick.cpp LIBRARIES softservo_framework LABELS vision integration
    TIMEOUT 300)
  add_dependencies(vision_pick softservo_sim softservo_features softservo_estimators softservo_controllers
    softservo_trackers softservo_cameras)
endif()

# The real --pick window under a virtual X server, clicked by xdotool (the
# packages xvfb, xauth and xdotool; scripts/install-deps.sh installs them).
find_program(XVFB_RUN xvfb-run)
find_program(XDOTOOL xdotool)
if(TARGET softservo AND TARGET softservo_sim AND XVFB_RUN AND XDOTOOL)
  add_test(NAME vision_pick_window
    COMMAND ${XVFB_RUN} -a ${CMAKE_CURRENT_SOURCE_DIR}/pick_window_test.sh $<TARGET_FILE:softservo>
            ${PROJECT_SOURCE_DIR}/configs/sim_point_2dof_vision.toml ${PROJECT_BINARY_DIR}/test-runs/pick-window)
  set_tests_properties(vision_pick_window PROPERTIES TIMEOUT 240 LABELS "vision;integration")
endif()

# The contour tracker on rendered scenes against the simulator's true outline.
if(TARGET sim_impl)
  add_library(contour_scenes STATIC contour_scenes.cpp)
  target_link_libraries(contour_scenes PUBLIC trackers_impl sim_impl opencv_imgcodecs opencv_imgproc)
  target_link_libraries(contour_scenes PRIVATE softservo_warnings)
  softservo_add_test(vision_contour SOURCES test_contour.cpp LIBRARIES contour_scenes LABELS vision)
endif()
