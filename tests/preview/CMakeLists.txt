# `bubbles preview` (render/preview): camera agreement with the path tracer, bubbles drawn,
# determinism, and the command itself (runs the built binary). Built with the preview only.
if(NOT TARGET bubbles_render_preview)
  return()
endif()
bubbles_test(preview_test LABELS unit SOURCES preview_test.cpp preview_command_test.cpp
  DEPS bubbles_render_preview bubbles_render_scene bubbles_scene)
target_compile_definitions(preview_test PRIVATE BUBBLES_EXE="$<TARGET_FILE:bubbles>")
target_include_directories(preview_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
add_dependencies(preview_test bubbles)
