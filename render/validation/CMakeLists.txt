# The renderer's validation cases (`bubbles validate render-csg`).
bubbles_library(bubbles_render_validation
  SOURCES render_cases.cpp
  DEPS bubbles_render_geometry bubbles_render_analytic bubbles_validation nlohmann_json::nlohmann_json)
