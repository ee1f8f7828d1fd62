# The Vulkan compute runtime and the kernels' host wrappers (issue 6). Built when
# BUBBLES_ENABLE_VULKAN is on; shaders come from bubbles_spirv (shaders/CMakeLists.txt).
bubbles_library(bubbles_vulkan SOURCES vulkan_context.cpp vector_ops.cpp scan.cpp
  DEPS bubbles_core bubbles_spirv Vulkan::Vulkan)

# Kernel families, one folder each (grid, pressure, levelset, sph), each its own library
# bubbles_vulkan_<family> with its shaders in shaders/<family>/.
foreach(family ${BUBBLES_VULKAN_FAMILIES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
