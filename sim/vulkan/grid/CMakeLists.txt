# Grid family of the Vulkan backend (issue 6): advection, solid velocity, extrapolation,
# the force phase and the step's reductions (max speed, finiteness, level-set volume),
# each mirroring its CPU function; shaders live in shaders/grid/.
bubbles_library(bubbles_vulkan_grid SOURCES grid_kernels.cpp grid_bench.cpp
  DEPS bubbles_vulkan bubbles_grid bubbles_levelset bubbles_core)
