# Grid family parity tests: every device kernel against its CPU function (lavapipe in CI).
bubbles_test(vulkan_grid_test LABELS unit SOURCES grid_kernels_test.cpp
  DEPS bubbles_vulkan_grid bubbles_grid bubbles_levelset bubbles_core)
