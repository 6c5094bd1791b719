# The conformance kit: black-box checks of every component kind, run by
# `softservo conformance`. A static library so the host links it and tests
# can drive it directly.

# The malloc-level allocation counter (allocation_counter.hpp). Whatever
# executable links it has its C allocator interposed; the `softservo` host
# gets it through the kit, the real-time tests link it directly. Under the
# sanitizers (ASan or TSan), which own malloc, it is built without the
# interposer and says so.
add_library(softservo_alloc_counter STATIC src/allocation_counter.cpp)
target_include_directories(softservo_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(softservo_alloc_counter PUBLIC Eigen3::Eigen)
target_link_libraries(softservo_alloc_counter PRIVATE softservo_warnings)
if(SOFTSERVO_SANITIZER_OWNS_MALLOC)
  target_compile_definitions(softservo_alloc_counter PRIVATE SOFTSERVO_NO_MALLOC_INTERPOSE)
endif()

add_library(softservo_conformance STATIC
  src/run.cpp
  src/suites.cpp
  src/isolate.cpp
  src/kit.cpp
  src/synthetic_images.cpp
  src/png_writer.cpp
  src/common_checks.cpp
  src/feature_checks.cpp
  src/estimator_checks.cpp
  src/controller_checks.cpp
  src/controller_exact_checks.cpp
  src/controller_loop.cpp
  src/controller_tall_checks.cpp
  src/estimator_tall_checks.cpp
  src/tracker_checks.cpp
  src/camera_checks.cpp
  src/robot_checks.cpp
  src/robot_support.cpp
  src/robot_peer_checks.cpp
  src/peer.cpp
  src/observer_checks.cpp)
target_include_directories(softservo_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(softservo_conformance PUBLIC softservo::sdk softservo_alloc_counter
  PRIVATE fmt::fmt opencv_imgproc)
target_link_libraries(softservo_conformance PRIVATE softservo_warnings)
