// bubbles_bench_render [--count N ...] [--repeats N] [--cells N] [--no-counts] [--no-full-frame]
// [--no-voxel] [--voxel-bubbles N] [--voxel-rmin R] [--json]: runs run_render_bench and prints its table
// (or, with --json, only the JSON; the app exposes the same as `bubbles bench render`).
#include <cstdlib>
#include <iostream>
#include <string>
#include "render/bench/render_bench.h"

int main(int argc, char** argv) {
  bubbles::render::RenderBenchOptions o;
  bool counts_given = false, json = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--count" && has_value) {
      if (!counts_given) o.bubble_counts.clear();
      counts_given = true;
      o.bubble_counts.push_back(std::atoll(argv[++a]));
    } else if (arg == "--repeats" && has_value) o.repeats = std::atoi(argv[++a]);
    else if (arg == "--cells" && has_value) o.cells = std::atoi(argv[++a]);
    else if (arg == "--voxel-rmin" && has_value) o.voxel_rmin_voxels = std::atof(argv[++a]);
    else if (arg == "--voxel-bubbles" && has_value) o.voxel_bubbles = std::atoll(argv[++a]);
    else if (arg == "--frame-bubbles" && has_value) o.frame_bubbles = std::atoll(argv[++a]);
    else if (arg == "--spp" && has_value) o.spp = std::atoi(argv[++a]);
    else if (arg == "--size" && a + 2 < argc) {
      o.width = std::atoi(argv[++a]);
      o.height = std::atoi(argv[++a]);
    } else if (arg == "--no-counts") o.bubble_counts.clear();
    else if (arg == "--no-full-frame") o.full_frame = false;
    else if (arg == "--no-voxel") o.voxel_baseline = false;
    else if (arg == "--json") json = true;
    else {
      std::cerr << "usage: bubbles_bench_render [--count N]... [--repeats N] [--cells N] [--voxel-bubbles N] [--voxel-rmin R] "
                   "[--frame-bubbles N] [--spp N] [--size W H] [--no-counts] [--no-full-frame] [--no-voxel] [--json]\n";
      return 2;
    }
  }
  const nlohmann::json r = bubbles::render::run_render_bench(o, json);
  if (json) std::cout << r.dump(2) << "\n";
  return 0;
}
