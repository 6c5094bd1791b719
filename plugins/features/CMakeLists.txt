# Deformation features (the paper's Section IV): one class per file in
# features_impl (linked directly by the tests), exported by one plugin library.
add_library(features_impl STATIC
  feature_checks.cpp
  point_feature.cpp
  distance_feature.cpp
  angle_feature.cpp
  curvature_feature.cpp
  fourier_contour_feature.cpp
  moments_feature.cpp
  centerline_feature.cpp)
target_include_directories(features_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(features_impl PUBLIC softservo::sdk)
target_link_libraries(features_impl PRIVATE softservo_warnings)

softservo_add_plugin(softservo_features SOURCES plugin.cpp LIBRARIES features_impl)
