# SPH bubbles (Hong et al. 2008, §3.2-§4): kernels, particle storage, neighbour search.
bubbles_library(bubbles_sph SOURCES kernels.cpp bubble_particles.cpp neighbor_grid.cpp sph_forces.cpp grid_transfer.cpp bubble_forces.cpp bubble_system.cpp DEPS bubbles_core bubbles_grid bubbles_levelset)

# Stand-alone timing of the neighbour grid: build + one poly6 density sweep.
add_executable(bubbles_bench_neighbors neighbor_bench_main.cpp)
target_link_libraries(bubbles_bench_neighbors PRIVATE bubbles_sph bubbles_warnings)
