bubbles_test(test_sph LABELS unit
  SOURCES test_kernels.cpp test_bubble_particles.cpp test_neighbor_grid.cpp test_sph_forces.cpp test_grid_transfer.cpp test_bubble_forces.cpp test_bubble_system.cpp
  DEPS bubbles_sph TBB::tbb)
