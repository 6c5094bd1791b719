# Fuzz targets: each folder builds its libFuzzer target when configured on its
# own with clang (scripts/fuzz.sh TARGET), and, inside the project, a replay of the
# inputs it keeps (earlier findings and seeds) as a normal ctest.
foreach(target robot_protocol pipeline_file study_file)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${target}/CMakeLists.txt)
    add_subdirectory(${target})
  endif()
endforeach()
