# Exact interval CSG of analytic water minus bubble spheres (the renderer's oracle).
bubbles_library(bubbles_render_analytic SOURCES analytic_csg.cpp DEPS bubbles_core)
