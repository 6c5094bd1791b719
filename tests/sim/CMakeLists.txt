# Simulator tests: mechanics, kinematics, camera/renderer, components.
softservo_add_test(test_sim_mechanics SOURCES test_mechanics.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_kinematics SOURCES test_kinematics.cpp LIBRARIES sim_impl LABELS sim)
# Label `threads` (scripts/test-tsan.sh): the renderer's helper thread draws
# deferred frames (test_sim_camera) and half of every split render
# (test_sim_render, test_sim_two_way_split).
softservo_add_test(test_sim_camera SOURCES test_camera.cpp LIBRARIES sim_impl opencv_imgcodecs opencv_calib3d
  LABELS sim threads)
softservo_add_test(test_sim_components SOURCES test_components.cpp LIBRARIES sim_impl LABELS sim)
# The default task through the host program (needs build/bin/softservo and
# the plugins): four whole simulated runs, a long test.
if(TARGET softservo)
  softservo_add_test(test_sim_task SOURCES test_sim_task.cpp
    LIBRARIES sim_impl nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus LABELS sim integration TIMEOUT 900
    LONG)
  # The configs/shape tasks, their oracle twins, rolled, noisy and stiffer runs: whole runs, ~70 s.
  softservo_add_test(test_shape_tasks SOURCES test_shape_tasks.cpp
    LIBRARIES nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Eigen3::Eigen LABELS sim integration TIMEOUT 600
    LONG)
  # The progress monitor, learning under noise and the command bound: a frozen
  # wrong estimate, then noisy runs of beam_s_bend, fig15a, beam_two_grippers.
  softservo_add_test(test_progress SOURCES test_progress.cpp
    LIBRARIES softservo::sdk nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus LABELS sim integration TIMEOUT 900
    LONG)
  # Start-up under a rolled camera: the beam at 170°, the plates at 90°, fig15a at 45° with noise; whole runs.
  softservo_add_test(test_rolled_startup SOURCES test_rolled_startup.cpp
    LIBRARIES nlohmann_json::nlohmann_json LABELS sim integration TIMEOUT 900 LONG)
  # Each configs/shape/contour_* task (m > n): its target re-recorded, the task,
  # three noise seeds, a rolled camera's target and the task under it: whole
  # runs, one test per task.
  foreach(task sponge_squeeze beam_s_bend sheet_corner_lift)
    softservo_add_test(test_contour_${task} SOURCES test_contour_${task}.cpp
      LIBRARIES nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Eigen3::Eigen LABELS sim integration
      TIMEOUT 900 LONG)
  endforeach()
  # Every configs/shape/*_ls.toml against its Broyden sibling: whole runs, ~20 s.
  softservo_add_test(test_shape_ls_contrast SOURCES test_shape_ls_contrast.cpp
    LIBRARIES nlohmann_json::nlohmann_json Eigen3::Eigen LABELS sim integration TIMEOUT 600 LONG)
endif()
# Interposes malloc: not with the sanitizers (ASan, TSan), which own the allocator.
if(NOT SOFTSERVO_SANITIZER_OWNS_MALLOC)
  softservo_add_test(test_sim_noalloc SOURCES test_sim_noalloc.cpp LIBRARIES sim_impl LABELS sim)
endif()
softservo_add_test(test_sim_robust_solve SOURCES test_robust_solve.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_tet10 SOURCES test_tet10.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_render SOURCES test_render_reference.cpp LIBRARIES sim_impl opencv_imgcodecs
  LABELS sim threads)
softservo_add_test(test_sim_true_outline SOURCES test_true_outline.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_two_way_split SOURCES test_two_way_split.cpp LIBRARIES sim_impl LABELS sim threads)
softservo_add_test(test_sim_solver_reuse SOURCES test_solver_reuse.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_contact SOURCES test_contact.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_contact_update SOURCES test_contact_update.cpp LIBRARIES sim_impl LABELS sim)
softservo_add_test(test_sim_grasp_region SOURCES test_grasp_region.cpp LIBRARIES sim_impl LABELS sim)
# A shape task's log.csv byte-identical twice with both cores busy. Not labelled
# `threads`: the busy threads are the test's own, the solver runs on the loop's
# thread alone, so ThreadSanitizer would have nothing of ours to watch.
if(TARGET softservo)
  softservo_add_test(test_sim_shape_determinism SOURCES test_shape_determinism.cpp
    LIBRARIES sim_impl LABELS sim integration TIMEOUT 600)
endif()
