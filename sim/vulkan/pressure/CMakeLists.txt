# Pressure family of the Vulkan backend (issue 6, helper PRESSURE): the free-surface and
# two-phase projections (device_projection, device_two_phase, their CG driver device_cg,
# surface tension in device_surface_tension), the multigrid preconditioner
# (device_multigrid) and the kernel bench. Shaders live in shaders/pressure/.
bubbles_library(bubbles_vulkan_pressure SOURCES device_cg.cpp device_multigrid.cpp device_projection.cpp device_surface_tension.cpp enclosed_regions.cpp
  device_two_phase.cpp pressure_bench.cpp
  DEPS bubbles_vulkan bubbles_pressure bubbles_grid bubbles_core)
