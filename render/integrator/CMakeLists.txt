# Path tracer, environment light and the water/air interface sampling. stb_image (HDR
# environments) stays in environment.cpp, included PRIVATE.
bubbles_library(bubbles_render_integrator
  SOURCES path_tracer.cpp environment.cpp dielectric.cpp
  DEPS bubbles_core bubbles_render_image TBB::tbb)
target_include_directories(bubbles_render_integrator SYSTEM PRIVATE ${STB_INCLUDE_DIR})
