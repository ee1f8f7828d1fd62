bubbles_test(test_sph LABELS unit
  SOURCES test_kernels.cpp test_bubble_particles.cpp test_neighbor_grid.cpp test_sph_forces.cpp test_grid_transfer.cpp test_bubble_forces.cpp test_bubble_system.cpp test_bubble_hard_cases.cpp test_self_induced.cpp
  DEPS bubbles_sph TBB::tbb)
# 100 000 bubbles in one grid cell (issue 4 hard case): tens of seconds.
bubbles_test(test_sph_slow LABELS slow SOURCES test_bubble_hard_cases_slow.cpp DEPS bubbles_sph TBB::tbb)
