# The renderer (DESIGN "Rendering"): one static library per folder. Embree, OpenEXR and
# stb stay in the few translation units that include them (STYLE 19), linked PRIVATE.
find_package(embree 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

foreach(family image analytic geometry integrator scene lookdev validation bench preview)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
