#pragma once
/// `bubbles info CACHE.vdb|DIR`: what a cache frame holds (grids, voxel and bubble counts,
/// radius range, metadata), or what a run folder's records say about the run (frames,
/// steps, bubbles, simulation and render seconds per frame), as text or one JSON object.
#include <string>

namespace bubbles {

/// Flags of `bubbles info`.
struct InfoCommandOptions {
  std::string path;        ///< a cache file (DIR/cache/NNNN.vdb) or a run folder (DIR)
  bool json = false;       ///< print exactly one JSON object on stdout
  bool per_frame = false;  ///< run folder: one line (JSON: one object) per frame
};

/// Prints the summary of `o.path`. Throws InputError naming the file when it is missing,
/// not a VDB, truncated or corrupt, or a folder without run.json / stats.jsonl.
void run_info(const InfoCommandOptions& o);

}  // namespace bubbles
