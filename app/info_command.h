#pragma once
/// `bubbles info CACHE.vdb`: what a cache frame holds (grids, voxel and bubble counts,
/// radius range, metadata), as text or one JSON object.
#include <string>

namespace bubbles {

/// Flags of `bubbles info`.
struct InfoCommandOptions {
  std::string path;   ///< a cache file (DIR/cache/NNNN.vdb)
  bool json = false;  ///< print exactly one JSON object on stdout
};

/// Prints the summary of `o.path`. Throws InputError naming the file when it is missing,
/// not a VDB, truncated or corrupt.
void run_info(const InfoCommandOptions& o);

}  // namespace bubbles
