# Level set kernels on the device (issue 6): reinitialisation by plane-parallel fast
# sweeping, the particle level set's particle kernels, and the reusable prefix scan and
# counting-sort binning they use.
bubbles_library(bubbles_vulkan_levelset
  SOURCES particle_binning.cpp device_reinitializer.cpp device_particle_level_set.cpp
          levelset_bench.cpp
  DEPS bubbles_vulkan bubbles_levelset)
