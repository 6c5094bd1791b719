softservo_add_bench(bench_vision_tracking
  SOURCES bench_tracking.cpp bench_contour.cpp
  LIBRARIES trackers_impl sim_impl opencv_imgproc opencv_video)
