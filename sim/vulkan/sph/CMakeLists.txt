# SPH family of the Vulkan backend (issue 6): prefix scan, neighbour grid, density and
# pair forces (eqs. 3, 4, 7, 8), and the per-bubble substep: grid transfers, forces and
# integration (eqs. 5, 6), reactions gathered per face, popping. Shaders in shaders/sph/.
bubbles_library(bubbles_vulkan_sph
  SOURCES sph_neighbor_grid.cpp sph_pair.cpp sph_pair_bench.cpp
          sph_bubble_substep.cpp sph_bubble_bench.cpp sph_bubble_system.cpp
  DEPS bubbles_vulkan bubbles_bench bubbles_sph bubbles_grid bubbles_levelset bubbles_core)
