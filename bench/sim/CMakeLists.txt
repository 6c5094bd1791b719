softservo_add_bench(bench_sim SOURCES bench_sim.cpp LIBRARIES sim_impl nlohmann_json::nlohmann_json)
# The whole-pipeline runs go through the host program, as a user runs them.
target_compile_definitions(bench_sim PRIVATE SOFTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
if(TARGET softservo)
  add_dependencies(bench_sim softservo)
endif()
# The solver's share of a shape task's cycle, from its kernels and their counts per cycle.
softservo_add_bench(bench_shape_solver SOURCES bench_shape_solver.cpp LIBRARIES sim_impl softservo_framework)
target_compile_definitions(bench_shape_solver PRIVATE SOFTSERVO_PLUGIN_DIR="${SOFTSERVO_PLUGIN_OUTPUT_DIR}")
# The renderer alone: frames per second of the default task's render.
softservo_add_bench(bench_render SOURCES bench_render.cpp LIBRARIES sim_impl)
