# Vulkan backend tests: they run on any Vulkan device (lavapipe in CI) and skip with the
# reason where none exists.
bubbles_test(vulkan_runtime_test LABELS unit SOURCES runtime_test.cpp
  DEPS bubbles_vulkan bubbles_backend bubbles_core)

foreach(family ${BUBBLES_VULKAN_FAMILIES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
