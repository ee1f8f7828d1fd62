# Benchmarks behind `bubbles bench` (the app calls run_projection_bench / run_sph_bench),
# plus small stand-alone runners that print the JSON.
bubbles_library(bubbles_bench SOURCES projection_bench.cpp sph_bench.cpp
  DEPS bubbles_pressure bubbles_sph nlohmann_json::nlohmann_json TBB::tbb)
add_executable(bubbles_bench_projection projection_bench_main.cpp)
target_link_libraries(bubbles_bench_projection PRIVATE bubbles_bench bubbles_warnings)
add_executable(bubbles_bench_sph sph_bench_main.cpp)
target_link_libraries(bubbles_bench_sph PRIVATE bubbles_bench bubbles_warnings)
# CPU kernels of the advection, level set and reinitialisation phases on a scene's real
# state, with output hashes for bitwise before/after comparisons (issue 8).
add_executable(bubbles_bench_advection advection_bench_main.cpp)
target_link_libraries(bubbles_bench_advection PRIVATE bubbles_solver bubbles_scene nlohmann_json::nlohmann_json
  TBB::tbb bubbles_warnings)
