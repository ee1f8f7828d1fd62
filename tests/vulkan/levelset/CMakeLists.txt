# Level set kernels on the device vs their CPU functions (issue 6).
bubbles_test(vulkan_levelset_test LABELS unit SOURCES levelset_kernels_test.cpp
  DEPS bubbles_vulkan_levelset bubbles_levelset bubbles_core)
# DeviceParticleLevelSet::reseed vs ParticleLevelSet::reseed (issue 6).
bubbles_test(vulkan_reseed_test LABELS unit SOURCES device_reseed_test.cpp
  DEPS bubbles_vulkan_levelset bubbles_levelset bubbles_grid bubbles_core)
