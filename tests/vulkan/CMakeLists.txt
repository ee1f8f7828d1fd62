# Vulkan backend tests: they run on any Vulkan device (lavapipe in CI) and skip with the
# reason where none exists.
bubbles_test(vulkan_runtime_test LABELS unit SOURCES runtime_test.cpp
  DEPS bubbles_vulkan bubbles_backend bubbles_core)

foreach(family ${BUBBLES_VULKAN_FAMILIES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()

# The whole step on the device against the CPU backend (issue 6's parity target).
bubbles_test(vulkan_stepper_test LABELS validation SOURCES stepper_test.cpp
  DEPS bubbles_validation bubbles_solver nlohmann_json::nlohmann_json)
