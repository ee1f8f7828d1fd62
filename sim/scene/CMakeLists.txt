# Scene files: TOML -> validated Scene, the schema table, and the reference it prints.

# scenes/default.toml is embedded into the library at build time (no generated file is
# committed; the built-in default scene needs no files at run time).
set(default_scene_toml ${PROJECT_SOURCE_DIR}/scenes/default.toml)
set(default_scene_cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene_text.cpp)
add_custom_command(
  OUTPUT ${default_scene_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${default_scene_toml} -DOUTPUT=${default_scene_cpp}
          -DHEADER=sim/scene/default_scene_text.h -DFUNCTION=default_scene_toml
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${default_scene_toml} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding scenes/default.toml"
  VERBATIM)

bubbles_library(bubbles_scene
  SOURCES
    checked_table.cpp
    memory_estimate.cpp
    scene_loader.cpp
    scene_reference.cpp
    scene_schema.cpp
    scene_sections.cpp
    spelling.cpp
    ${default_scene_cpp}
  DEPS bubbles_core bubbles_sph)
# toml++ stays private: only scene_loader.cpp includes it.
target_link_libraries(bubbles_scene PRIVATE tomlplusplus::tomlplusplus)

# Prints the scene reference; regenerate the docs with
#   build/sim/scene/bubbles_scene_doc > docs/scenes.md
add_executable(bubbles_scene_doc scene_doc_main.cpp)
target_link_libraries(bubbles_scene_doc PRIVATE bubbles_scene bubbles_warnings)
