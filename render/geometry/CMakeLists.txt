# Water minus bubbles on Embree (issue 5). Embree stays PRIVATE (STYLE 19).
bubbles_library(bubbles_render_geometry
  SOURCES embree_csg_scene.cpp level_set_field.cpp bubble_hash_grid.cpp
  DEPS bubbles_core bubbles_grid)
target_link_libraries(bubbles_render_geometry PRIVATE embree)
