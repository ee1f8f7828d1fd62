# Film output: tonemapping, PNG (stb) and EXR (OpenEXR) writers. stb and OpenEXR stay in
# image.cpp (STYLE 19): linked / included PRIVATE.
bubbles_library(bubbles_render_image SOURCES image.cpp DEPS bubbles_core bubbles_io)
target_link_libraries(bubbles_render_image PRIVATE OpenEXR::OpenEXR)
target_include_directories(bubbles_render_image SYSTEM PRIVATE ${STB_INCLUDE_DIR})
