# Grid family parity tests: every device kernel against its CPU function (lavapipe in CI).
bubbles_test(vulkan_grid_test LABELS unit SOURCES grid_kernels_test.cpp
  DEPS bubbles_vulkan_grid bubbles_grid bubbles_levelset bubbles_core)
# The device viscosity solve against ViscositySolver (and its inputs) on the same scenes.
bubbles_test(vulkan_device_viscosity_test LABELS unit SOURCES device_viscosity_test.cpp
  DEPS bubbles_vulkan_grid bubbles_viscosity bubbles_grid bubbles_levelset bubbles_core)
