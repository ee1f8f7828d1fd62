# Headless rasterised preview (`bubbles preview`, issue 7): the water level set meshed with
# OpenVDB's volumeToMesh, bubbles as instanced low-poly spheres, the scene's meshes, drawn
# through a small headless-GL interface (headless_gl.h) whose one implementation is OSMesa.
# Built when OSMesa is found (Debian: libosmesa6-dev); -DBUBBLES_ENABLE_OSMESA=ON makes it
# required. Without it, `bubbles preview` reports that the build has no preview.
# OSMesa exports the whole GL API itself (Mesa's llvmpipe), so libOSMesa is the only GL
# library linked: no libGL beside it. OpenVDB stays in water_mesher.cpp (STYLE 19).
find_path(BUBBLES_OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(BUBBLES_OSMESA_LIBRARY NAMES OSMesa OSMesa16)
mark_as_advanced(BUBBLES_OSMESA_INCLUDE_DIR BUBBLES_OSMESA_LIBRARY)
if(NOT BUBBLES_OSMESA_INCLUDE_DIR OR NOT BUBBLES_OSMESA_LIBRARY)
  if(BUBBLES_ENABLE_OSMESA)
    message(FATAL_ERROR "BUBBLES_ENABLE_OSMESA=ON needs OSMesa (Debian: libosmesa6-dev; ./setup.sh installs it)")
  endif()
  message(STATUS "OSMesa not found: `bubbles preview` is not built (Debian: libosmesa6-dev)")
  return()
endif()
message(STATUS "OSMesa preview: ${BUBBLES_OSMESA_LIBRARY}")

find_package(BubblesOpenVDB REQUIRED)
bubbles_library(bubbles_render_preview
  SOURCES headless_gl.cpp osmesa_context.cpp preview_camera.cpp water_mesher.cpp preview_renderer.cpp
  DEPS bubbles_core bubbles_render_scene)
target_include_directories(bubbles_render_preview SYSTEM PRIVATE ${BUBBLES_OSMESA_INCLUDE_DIR})
target_link_libraries(bubbles_render_preview PRIVATE ${BUBBLES_OSMESA_LIBRARY} BubblesOpenVDB::OpenVDB)
# app/preview_command.cpp compiles the real command only when this library is linked.
target_compile_definitions(bubbles_render_preview PUBLIC BUBBLES_HAVE_PREVIEW=1)
