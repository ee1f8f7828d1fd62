# `bubbles bench render` (issue 5, "Performance"): the CSG scene's build time and ray
# throughput, one full frame, and the OpenVDB voxel baseline. OpenVDB is linked PRIVATE:
# only voxel_baseline.cpp includes it (STYLE 19).
find_package(BubblesOpenVDB REQUIRED)
bubbles_library(bubbles_render_bench SOURCES render_bench.cpp bench_scene.cpp voxel_baseline.cpp
  DEPS bubbles_render_geometry bubbles_render_analytic bubbles_render_integrator bubbles_render_image
       bubbles_bench nlohmann_json::nlohmann_json TBB::tbb)
target_link_libraries(bubbles_render_bench PRIVATE BubblesOpenVDB::OpenVDB)
# Stand-alone runner: prints the table (or the JSON with --json).
add_executable(bubbles_bench_render render_bench_main.cpp)
target_link_libraries(bubbles_bench_render PRIVATE bubbles_render_bench bubbles_warnings)
