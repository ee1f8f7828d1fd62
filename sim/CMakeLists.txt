# The simulation library, one static library per family so a change in one family
# rebuilds only its dependants. `bubbles_sim` bundles them for the app.
add_subdirectory(core)
if(BUBBLES_ENABLE_VULKAN)
  add_subdirectory(vulkan)
endif()
add_subdirectory(backend)
add_subdirectory(grid)
add_subdirectory(levelset)
add_subdirectory(sph)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(solver)
add_subdirectory(validation)
add_subdirectory(bench)

add_library(bubbles_sim INTERFACE)
target_link_libraries(bubbles_sim INTERFACE
  bubbles_core bubbles_backend bubbles_grid bubbles_pressure bubbles_viscosity bubbles_levelset bubbles_sph bubbles_scene bubbles_io
  bubbles_solver bubbles_validation bubbles_bench)
