bubbles_test(render_scene_test LABELS render
  SOURCES frame_builder_test.cpp
  DEPS bubbles_render_scene)
