# The render benchmark's pieces on tiny inputs (seconds in all).
bubbles_test(render_bench_test LABELS render
  SOURCES voxel_baseline_test.cpp render_bench_test.cpp
  DEPS bubbles_render_bench)
