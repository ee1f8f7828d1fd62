# Parity tests of the pressure Vulkan kernels against the CPU projection and multigrid.
bubbles_test(vulkan_pressure_test LABELS unit SOURCES multigrid_parity_test.cpp projection_parity_test.cpp
  two_phase_parity_test.cpp surface_tension_parity_test.cpp
  DEPS bubbles_vulkan_pressure bubbles_vulkan bubbles_pressure bubbles_grid bubbles_core)
