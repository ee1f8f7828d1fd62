# Frame building: what the renderer draws (water level set, bubbles, meshes) from a still
# scene, a simulation state or a cache frame.
bubbles_library(bubbles_render_scene SOURCES frame_builder.cpp
  DEPS bubbles_scene bubbles_sph bubbles_io bubbles_core)
