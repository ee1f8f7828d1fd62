bubbles_test(render_integrator_test LABELS render
  SOURCES fresnel_test.cpp path_tracer_test.cpp
  DEPS bubbles_render_integrator bubbles_render_analytic bubbles_render_image)
target_include_directories(render_integrator_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
