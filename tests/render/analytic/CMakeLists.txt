bubbles_test(render_analytic_test LABELS render
  SOURCES analytic_csg_test.cpp analytic_geometry_test.cpp
  DEPS bubbles_render_analytic)
