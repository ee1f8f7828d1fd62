# Scene files: malformed scenes, round trips, the docs-drift check, shipped scenes.
bubbles_test(test_scene LABELS unit
  SOURCES
    scene_errors_test.cpp
    scene_values_test.cpp
    scene_reference_test.cpp
    scene_files_test.cpp
    memory_estimate_test.cpp
    render_sections_test.cpp
  DEPS bubbles_scene)
