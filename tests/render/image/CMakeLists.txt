bubbles_test(render_image_test LABELS render
  SOURCES image_test.cpp
  DEPS bubbles_render_image bubbles_io)
target_include_directories(render_image_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
