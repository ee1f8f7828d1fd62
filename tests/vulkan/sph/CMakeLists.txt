# Parity tests of the SPH Vulkan kernels against the CPU functions they mirror.
bubbles_test(vulkan_sph_test LABELS unit
  SOURCES sph_neighbor_grid_test.cpp sph_pair_test.cpp
          sph_bubble_transfer_test.cpp sph_bubble_reaction_test.cpp sph_bubble_substep_test.cpp
          sph_bubble_system_test.cpp
  DEPS bubbles_vulkan_sph bubbles_vulkan bubbles_sph bubbles_grid bubbles_core)
