softservo_add_bench(bench_sim SOURCES bench_sim.cpp LIBRARIES sim_impl nlohmann_json::nlohmann_json)
# The whole-pipeline runs go through the host program, as a user runs them.
target_compile_definitions(bench_sim PRIVATE SOFTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
if(TARGET softservo)
  add_dependencies(bench_sim softservo)
endif()
