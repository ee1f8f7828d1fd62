bubbles_test(render_validation_test LABELS render
  SOURCES render_cases_test.cpp
  DEPS bubbles_render_validation)
