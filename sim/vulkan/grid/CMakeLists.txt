# Grid family of the Vulkan backend (issue 6): advection, solid velocity, extrapolation,
# the force phase and the step's reductions (max speed, finiteness, level-set volume),
# each mirroring its CPU function; shaders live in shaders/grid/.
bubbles_library(bubbles_vulkan_grid SOURCES grid_kernels.cpp grid_bench.cpp
  DEPS bubbles_vulkan bubbles_grid bubbles_levelset bubbles_core)
# Stand-alone driver of bench_grid_kernels (not a test: it only prints timings).
add_executable(bubbles_grid_bench grid_bench_main.cpp)
target_link_libraries(bubbles_grid_bench PRIVATE bubbles_vulkan_grid bubbles_warnings)
