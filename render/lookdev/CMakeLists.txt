# Lookdev: --vary parsing, the label font, the contact sheet and run_lookdev (one Embree
# scene, every variant rendered by the path tracer, PNGs through the image writers).
bubbles_library(bubbles_render_lookdev
  SOURCES lookdev.cpp run_lookdev.cpp bitmap_font.cpp contact_sheet.cpp
  DEPS bubbles_core bubbles_io bubbles_scene bubbles_render_geometry bubbles_render_integrator bubbles_render_image)
