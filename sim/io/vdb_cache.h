#pragma once
/// Per-frame OpenVDB cache of the water level set (DESIGN "Files": grid `surface`,
/// class level set; metadata frame, time, scene hash, version). OpenVDB's headers stay
/// in vdb_cache.cpp (STYLE 19): this header uses the project's plain types only.
#include <span>
#include <string>
#include <vector>
#include "sim/core/array3.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// What a cache file says about the frame it holds.
struct FrameMeta {
  int frame = 0;            ///< 1-based frame number
  double time = 0;          ///< simulated time at the end of the frame (s)
  std::string scene_hash;   ///< Scene::hash of the scene that produced it
  std::string version;      ///< bubbles version that wrote it
};

/// Narrow-band half width of the cached level set, in cells: voxels with
/// |phi| < kSurfaceBandCells * dx are stored (active); the background is 3 dx.
inline constexpr float kSurfaceBandCells = 3.0f;

/// One bubble as cached: centre (m, world), radius (m; the point attribute "pscale") and
/// velocity (m/s; attribute "v").
struct CachedBubble {
  Vec3f position{};
  float radius = 0.0f;
  Vec3f velocity{};
};

/// Writes one frame: the level set as write_surface_vdb does (grid "surface") plus an
/// OpenVDB point grid "bubbles" (PointDataGrid, one point per bubble at its world
/// position, float attribute "pscale" = radius in m, vec3f attribute "v" in m/s; the
/// grid is written, empty, when there are no bubbles), metadata on both as on "surface".
/// Written atomically; throws WriteError when the file cannot be written.
void write_frame_vdb(const std::string& path, const GridDesc& g, const Array3f& phi,
                     std::span<const CachedBubble> bubbles, const FrameMeta& m);

/// Writes the level set `phi` (m, cell-centred on grid `g`, negative in water) to
/// `path` as an OpenVDB FloatGrid named "surface" of class level set. Voxel (i,j,k)
/// has its centre at g.cell_center(i,j,k) (voxel size g.dx). Only the narrow band
/// |phi| < 3 dx is active; other voxels read back as -3 dx inside and +3 dx outside.
/// The domain's res and origin are stored as metadata ("domain_res", "domain_origin")
/// beside frame, time, scene_hash and version. Written atomically (write_file_atomic);
/// throws WriteError when the file cannot be written.
void write_surface_vdb(const std::string& path, const GridDesc& g, const Array3f& phi, const FrameMeta& m);

/// A level-set frame read back from a cache file.
struct SurfaceFrame {
  GridDesc grid;     ///< the domain the frame was written on (from its metadata)
  Array3f phi;       ///< level set (m) on grid.res cells; |phi| clamped to 3 dx off the band
  FrameMeta meta;
  int64_t active_voxels = 0;  ///< stored narrow-band voxels
  std::vector<CachedBubble> bubbles;  ///< the "bubbles" point grid (empty when the file has none)
};

/// Reads a file written by write_frame_vdb or write_surface_vdb (bubbles read when the
/// file has a "bubbles" point grid). Throws InputError naming the file when it
/// is missing, not a VDB, truncated or corrupt, or has no level-set grid "surface".
/// A file from another tool (no domain metadata) gets the bounding box of its active
/// voxels as its domain.
SurfaceFrame read_surface_vdb(const std::string& path);

/// The cache file name of a frame: 4-digit zero-padded number, "0001.vdb".
std::string frame_file_name(int frame);

}  // namespace bubbles

namespace bubbles {

/// One grid of a cache file, as `bubbles info` lists it (any grid the file holds, ours or
/// another tool's).
struct CacheGridInfo {
  std::string name;           ///< grid name ("surface", "bubbles", ...)
  std::string value_type;     ///< OpenVDB value type name ("float", "ptdataidx32", ...)
  std::string grid_class;     ///< OpenVDB grid class ("level set", "fog volume", "unknown", ...)
  bool point_grid = false;    ///< an OpenVDB PointDataGrid
  double voxel_size = 0;      ///< voxel edge (m), x axis of the grid's transform
  int64_t active_voxels = 0;  ///< active voxels (for a point grid: voxels holding points)
  bool empty = true;          ///< no active voxel: the bounding boxes below are zero
  Vec3i index_min{}, index_max{};  ///< bounding box of the active voxels, index space, inclusive
  Vec3f world_min{}, world_max{};  ///< the same box in world space (m), voxel faces (not centres)
  int64_t points = 0;                   ///< points of a point grid (0 otherwise)
  std::vector<std::string> attributes;  ///< point attribute names of a point grid, in file order
};

/// A cache file as `bubbles info` shows it: the frame read_surface_vdb returns, and every
/// grid of the file in file order.
struct CacheFileInfo {
  SurfaceFrame frame;
  std::vector<CacheGridInfo> grids;
};

/// Reads `path` as read_surface_vdb does (same checks, same InputErrors) and describes
/// each of its grids.
CacheFileInfo read_cache_file_info(const std::string& path);

}  // namespace bubbles
