softservo_add_bench(bench_vision_tracking
  SOURCES bench_tracking.cpp bench_contour.cpp
  LIBRARIES trackers_impl sim_impl opencv_imgproc opencv_video)
softservo_add_bench(bench_media SOURCES bench_media.cpp LIBRARIES media_impl opencv_imgproc opencv_videoio)
