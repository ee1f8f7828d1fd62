# Grid family of the Vulkan backend (issue 6): advection, solid velocity, extrapolation,
# the force phase and the step's reductions (max speed, finiteness, level-set volume),
# and the implicit viscosity solve (device_viscosity.h), each mirroring its CPU function;
# shaders live in shaders/grid/.
bubbles_library(bubbles_vulkan_grid SOURCES grid_kernels.cpp grid_bench.cpp device_viscosity.cpp
  DEPS bubbles_vulkan bubbles_grid bubbles_viscosity bubbles_levelset bubbles_core)
