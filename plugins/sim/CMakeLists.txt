# The simulated world: sim_impl holds the classes (tests and tools link it
# directly), softservo_sim is the plugin the host loads.
add_library(sim_impl STATIC
  src/mesh.cpp
  src/material.cpp
  src/tet10.cpp
  src/solver.cpp
  src/solver_robust.cpp
  src/contact.cpp
  src/contact_update.cpp
  src/grasp_region.cpp
  src/body.cpp
  src/kinematics.cpp
  src/camera_model.cpp
  src/renderer.cpp
  src/two_way_split.cpp
  src/silhouette.cpp
  src/world.cpp
  src/arm.cpp
  src/rotary.cpp
  src/camera.cpp
  src/truth.cpp
  src/oracle.cpp
  src/outline_truth.cpp)
target_include_directories(sim_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sim_impl PUBLIC softservo::sdk outline_geometry Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d Threads::Threads)
target_link_libraries(sim_impl PRIVATE softservo_warnings)
# The per-cycle hot paths (element forces and tangents, the rasteriser) at
# -O3 in optimised builds: at -O2 GCC leaves Eigen's fixed-size 3×3 kernels
# as out-of-line calls. Without -ffast-math (and without FMA in the baseline
# x86-64 target) the results are the same bits.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(src/material.cpp src/tet10.cpp src/solver.cpp src/renderer.cpp
                              PROPERTIES COMPILE_OPTIONS -O3)
endif()

softservo_add_plugin(softservo_sim SOURCES plugin.cpp LIBRARIES sim_impl)
