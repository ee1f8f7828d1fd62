// The only translation unit of sim/ that includes OpenVDB (STYLE 19).
#include "sim/io/vdb_cache.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <sstream>
#include <utility>
#include <openvdb/openvdb.h>
#include <openvdb/io/Stream.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointCount.h>
#include <openvdb/points/PointDataGrid.h>
#include <openvdb/tools/PointIndexGrid.h>
#include <openvdb/tools/SignedFloodFill.h>
#include "sim/core/error.h"
#include "sim/io/atomic_file.h"

namespace bubbles {

namespace {

constexpr const char* kGridName = "surface";
constexpr const char* kBubbleGridName = "bubbles";
constexpr const char* kRadiusAttr = "pscale";
constexpr const char* kVelocityAttr = "v";

// Integrity digest. OpenVDB does not check what it reads: a truncated or damaged file
// can corrupt memory inside io::Stream (seen with blosc leaf buffers). So the writer
// stores an FNV-1a 64 digest of the whole file as the file-level string metadata
// "bubbles_digest" = "fnv1a64:<16 hex>", computed with the 16 hex digits replaced by
// '?', and the reader checks it before OpenVDB parses a byte. File metadata precedes
// the grids in the VDB layout, so the tag is found near the start.
constexpr std::string_view kDigestTag = "fnv1a64:";
constexpr size_t kDigestHex = 16;
constexpr size_t kDigestSearchBytes = 4096;

uint64_t fnv1a64(std::string_view bytes, size_t skip_at, size_t skip_len) {
  uint64_t h = 1469598103934665603ULL;
  for (size_t n = 0; n < bytes.size(); ++n) {
    const unsigned char c = (n >= skip_at && n < skip_at + skip_len) ? '?' : static_cast<unsigned char>(bytes[n]);
    h = (h ^ c) * 1099511628211ULL;
  }
  return h;
}

// Offset of the digest's hex digits, or npos when the file carries no digest.
size_t find_digest(std::string_view bytes) {
  const size_t at = bytes.substr(0, kDigestSearchBytes).find(kDigestTag);
  if (at == std::string_view::npos || at + kDigestTag.size() + kDigestHex > bytes.size()) return std::string_view::npos;
  return at + kDigestTag.size();
}

// Cell (i,j,k) of the domain <-> OpenVDB index coordinate (i,j,k): same integers, the
// transform puts index (0,0,0) at the centre of cell (0,0,0).
openvdb::math::Transform::Ptr cell_centre_transform(const GridDesc& g) {
  auto xf = openvdb::math::Transform::createLinearTransform(double(g.dx));
  const Vec3f c0 = g.cell_center(0, 0, 0);
  xf->postTranslate(openvdb::Vec3d(c0.x, c0.y, c0.z));
  return xf;
}

[[noreturn]] void bad_file(const std::string& path, const std::string& why) {
  throw InputError(path, 0, "", "cannot read cache file: " + why);
}

namespace pts = openvdb::points;

// Metadata of both grids: frame, time, scene hash, version and the domain.
void insert_frame_meta(openvdb::GridBase& grid, const GridDesc& g, const FrameMeta& m) {
  grid.insertMeta("frame", openvdb::Int32Metadata(m.frame));
  grid.insertMeta("time", openvdb::DoubleMetadata(m.time));
  grid.insertMeta("scene_hash", openvdb::StringMetadata(m.scene_hash));
  grid.insertMeta("version", openvdb::StringMetadata(m.version));
  grid.insertMeta("domain_res", openvdb::Vec3IMetadata(openvdb::Vec3i(g.res.x, g.res.y, g.res.z)));
  grid.insertMeta("domain_origin", openvdb::Vec3DMetadata(openvdb::Vec3d(g.origin.x, g.origin.y, g.origin.z)));
}

// The level set as grid "surface": narrow band active, flood-filled signs elsewhere.
openvdb::FloatGrid::Ptr make_surface_grid(const GridDesc& g, const Array3f& phi) {
  BUBBLES_CHECK(phi.size() == g.res);
  const float band = kSurfaceBandCells * g.dx;

  // Step 1: the narrow band as active voxels (background +3 dx, outside).
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(band);
  grid->setName(kGridName);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setTransform(cell_centre_transform(g));
  {
    openvdb::FloatGrid::Accessor acc = grid->getAccessor();
    for (int k = 0; k < g.res.z; ++k)
      for (int j = 0; j < g.res.y; ++j)
        for (int i = 0; i < g.res.x; ++i) {
          const float v = phi(i, j, k);
          if (std::fabs(v) < band) acc.setValueOn(openvdb::Coord(i, j, k), v);
        }
  }
  // Step 2: inactive voxels and tiles inside the water get -background, so a reader
  // sees the right sign everywhere (OpenVDB's level-set convention).
  openvdb::tools::signedFloodFill(grid->tree());
  // With no band (the domain all water or all air) there is no sign to flood from:
  // an all-water domain gets inactive -background tiles over its box.
  if (grid->tree().activeVoxelCount() == 0 && phi.count() > 0 && phi[0] < 0)
    grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(0, 0, 0), openvdb::Coord(g.res.x - 1, g.res.y - 1, g.res.z - 1)),
                      -band, /*active=*/false);
  return grid;
}

// The bubbles as point grid "bubbles" on the cell-centre transform of `g` (voxel size
// dx): position "P" voxel-local with no quantisation (NullCodec), "pscale" and "v"
// 32-bit floats (NullCodec). OpenVDB orders the points by voxel; the point index grid
// that ordered the positions orders the attributes too, so each point keeps its values.
pts::PointDataGrid::Ptr make_bubble_grid(const GridDesc& g, std::span<const CachedBubble> bubbles) {
  const size_t n = bubbles.size();
  std::vector<openvdb::Vec3f> positions(n), velocities(n);
  std::vector<float> radii(n);
  for (size_t i = 0; i < n; ++i) {
    const CachedBubble& b = bubbles[i];
    BUBBLES_CHECK(std::isfinite(b.position.x) && std::isfinite(b.position.y) && std::isfinite(b.position.z));
    positions[i] = openvdb::Vec3f(b.position.x, b.position.y, b.position.z);
    velocities[i] = openvdb::Vec3f(b.velocity.x, b.velocity.y, b.velocity.z);
    radii[i] = b.radius;
  }
  const openvdb::math::Transform::Ptr xf = cell_centre_transform(g);
  const pts::PointAttributeVector<openvdb::Vec3f> position_list(positions);
  const openvdb::tools::PointIndexGrid::Ptr index =
      openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(position_list, *xf);
  pts::PointDataGrid::Ptr grid =
      pts::createPointDataGrid<pts::NullCodec, pts::PointDataGrid>(*index, position_list, *xf);
  pts::appendAttribute<float, pts::NullCodec>(grid->tree(), kRadiusAttr);
  pts::appendAttribute<openvdb::Vec3f, pts::NullCodec>(grid->tree(), kVelocityAttr);
  pts::populateAttribute(grid->tree(), index->tree(), kRadiusAttr, pts::PointAttributeVector<float>(radii));
  pts::populateAttribute(grid->tree(), index->tree(), kVelocityAttr, pts::PointAttributeVector<openvdb::Vec3f>(velocities));
  grid->setName(kBubbleGridName);
  return grid;
}

// OpenVDB stamps every file with a random UUID (the 36 characters after the magic, the
// format and library versions and the grid-offsets flag). It identifies a file for
// OpenVDB's delayed loading only; a random one would make two runs of the same scene
// write different bytes for the same frame. It is replaced by one derived from the
// file's contents (FNV-1a 64 of the file with the UUID masked, and of its reverse), so
// equal frames are equal files and different frames still get different UUIDs.
void make_uuid_deterministic(std::string& bytes) {
  constexpr size_t kAt = 8 + 4 + 4 + 4 + 1, kLen = 36;
  if (bytes.size() < kAt + kLen) return;
  const std::string_view uuid(bytes.data() + kAt, kLen);
  if (uuid[8] != '-' || uuid[13] != '-' || uuid[18] != '-' || uuid[23] != '-') return;  // another layout: keep it
  const uint64_t a = fnv1a64(bytes, kAt, kLen);
  const std::string reversed(bytes.rbegin(), bytes.rend());
  const uint64_t b = fnv1a64(reversed, bytes.size() - kAt - kLen, kLen);
  char text[40];
  std::snprintf(text, sizeof text, "%08llx-%04llx-%04llx-%04llx-%012llx", static_cast<unsigned long long>(a >> 32),
                static_cast<unsigned long long>((a >> 16) & 0xffff), static_cast<unsigned long long>(a & 0xffff),
                static_cast<unsigned long long>(b >> 48), static_cast<unsigned long long>(b & 0xffffffffffffULL));
  bytes.replace(kAt, kLen, text, kLen);
}

// Serialises `grids` in memory with the digest, then one atomic write (temp name + fsync
// + rename).
void write_grids(const std::string& path, const openvdb::GridCPtrVec& grids) {
  std::ostringstream os(std::ios::binary);
  {
    openvdb::io::Stream out(os);
    out.setCompression(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    openvdb::MetaMap file_meta;
    file_meta.insertMeta("bubbles_digest", openvdb::StringMetadata(std::string(kDigestTag) + std::string(kDigestHex, '?')));
    out.write(grids, file_meta);
  }
  std::string bytes = os.str();
  make_uuid_deterministic(bytes);
  const size_t at = find_digest(bytes);
  BUBBLES_CHECK(at != std::string::npos);
  char hex[kDigestHex + 1];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes, at, kDigestHex)));
  bytes.replace(at, kDigestHex, hex, kDigestHex);
  write_file_atomic(path, bytes);
}

// The level set and, when `bubbles` is given, the point grid: one file.
void write_frame(const std::string& path, const GridDesc& g, const Array3f& phi,
                 const std::span<const CachedBubble>* bubbles, const FrameMeta& m) {
  openvdb::initialize();
  openvdb::GridCPtrVec grids;
  openvdb::FloatGrid::Ptr surface = make_surface_grid(g, phi);
  insert_frame_meta(*surface, g, m);
  grids.push_back(surface);
  if (bubbles) {
    pts::PointDataGrid::Ptr points = make_bubble_grid(g, *bubbles);
    insert_frame_meta(*points, g, m);
    grids.push_back(points);
  }
  write_grids(path, grids);
}

// OpenVDB trusts the length fields it reads: a 453-byte file with a 3 GB string length
// in its file-level metadata made it allocate 5 GB before failing (found by the cache
// fuzz target, tests/fuzz). For a file without our digest (another tool's), this walks
// the framing OpenVDB reads first (header; file-level metadata: count, then per entry
// name, type name and value, each length-prefixed; grid count; the first grid's name and
// type, which must be a registered grid type) and refuses the file when a length or
// count cannot fit in what is left of it.
// Grid contents after that are OpenVDB's to check (docs/design.md, "Files and faults").
void check_foreign_framing(const std::string& path, std::string_view bytes) {
  size_t at = 8;  // int64 magic
  auto need = [&](size_t n, const char* what) {
    if (bytes.size() - at < n) bad_file(path, std::string("truncated or damaged VDB header (") + what + ")");
  };
  auto u32 = [&](const char* what) {
    need(4, what);
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    at += 4;
    return v;
  };
  auto skip_string = [&](const char* what) {
    const uint32_t len = u32(what);
    need(len, what);
    at += len;
  };
  const uint32_t version = u32("file version");
  // The layouts walked here are those of OpenVDB 3 to 10 (file versions 222-224); an
  // older or newer file is refused rather than handed to OpenVDB unchecked.
  if (version < 222 || version > 224)
    bad_file(path, "unsupported VDB file version " + std::to_string(version) + " (this reader takes 222-224)");
  need(8 + 1 + 36, "library version, offsets flag, uuid");
  at += 8 + 1 + 36;
  const uint32_t entries = u32("metadata count");
  if (entries > (bytes.size() - at) / 12) bad_file(path, "damaged VDB header (metadata count)");
  for (uint32_t e = 0; e < entries; ++e) {
    skip_string("metadata name");
    skip_string("metadata type");
    skip_string("metadata value");
  }
  const uint32_t grids = u32("grid count");
  if (grids > (bytes.size() - at) / 8) bad_file(path, "damaged VDB header (grid count)");
  if (grids == 0) return;
  skip_string("grid name");
  const uint32_t type_len = u32("grid type");
  need(type_len, "grid type");
  // OpenVDB appends "_HalfFloat" to the type of a grid saved at half precision.
  std::string type(bytes.data() + at, type_len);
  if (const size_t h = type.find("_HalfFloat"); h != std::string::npos) type.erase(h);
  if (!openvdb::GridBase::isRegistered(type)) bad_file(path, "damaged VDB header (unknown grid type)");
}

// The whole file in memory, its digest checked before OpenVDB sees it, then parsed
// eagerly (no delayed loading) from memory.
openvdb::GridPtrVecPtr parse_checked(const std::string& path) {
  openvdb::initialize();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) bad_file(path, "no such file");

  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) bad_file(path, "cannot open");
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) bad_file(path, "read error");
  }
  static constexpr char kVdbMagic[4] = {0x20, 0x42, 0x44, 0x56};  // int32 0x56444220 " BDV", little endian
  if (bytes.size() < 8 || bytes.compare(0, 4, kVdbMagic, 4) != 0) bad_file(path, "not a VDB file (bad magic number)");
  const size_t at = find_digest(bytes);
  if (at != std::string::npos) {
    char hex[kDigestHex + 1];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes, at, kDigestHex)));
    if (bytes.compare(at, kDigestHex, hex, kDigestHex) != 0)
      bad_file(path, "file is truncated or damaged (digest mismatch)");
  }
  // A file without a digest came from another tool: OpenVDB parses it, after a check
  // that every length field it will allocate by before the first grid fits in the file.
  if (at == std::string::npos) check_foreign_framing(path, bytes);

  openvdb::GridPtrVecPtr grids;
  try {
    std::istringstream in(bytes, std::ios::binary);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    grids = stream.getGrids();
  } catch (const std::exception& e) {
    bad_file(path, std::string("not a valid VDB file (") + e.what() + ")");
  }
  if (!grids) bad_file(path, "no grids");
  return grids;
}

// Level set, domain and metadata from grid "surface".
SurfaceFrame read_surface(const std::string& path, const openvdb::GridPtrVec& grids) {
  openvdb::FloatGrid::Ptr grid;
  for (const openvdb::GridBase::Ptr& base : grids)
    if (base && base->getName() == kGridName) grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) bad_file(path, "no float grid named 'surface'");
  if (grid->getGridClass() != openvdb::GRID_LEVEL_SET) bad_file(path, "grid 'surface' is not a level set");
  const openvdb::math::Transform& xf = grid->transform();
  if (!xf.isLinear() || !xf.hasUniformScale()) bad_file(path, "grid 'surface' has a non-uniform transform");

  SurfaceFrame f;
  // Domain: cell size and origin from the transform; res from metadata (or the band's box).
  const double dx = xf.voxelSize()[0];
  if (!(dx > 0) || !std::isfinite(dx)) bad_file(path, "grid 'surface' has a bad voxel size");
  f.grid.dx = float(dx);
  Vec3i lo{0, 0, 0};
  if (auto res = grid->getMetadata<openvdb::Vec3IMetadata>("domain_res")) {
    f.grid.res = Vec3i(res->value().x(), res->value().y(), res->value().z());
  } else {
    const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    if (box.empty()) bad_file(path, "grid 'surface' is empty and has no 'domain_res'");
    lo = Vec3i(box.min().x(), box.min().y(), box.min().z());
    f.grid.res = Vec3i(box.dim().x(), box.dim().y(), box.dim().z());
  }
  if (f.grid.res.x <= 0 || f.grid.res.y <= 0 || f.grid.res.z <= 0 || f.grid.res.volume() > (int64_t(1) << 32))
    bad_file(path, "grid 'surface' has an impossible domain size");
  const openvdb::Vec3d w0 = xf.indexToWorld(openvdb::Vec3d(lo.x, lo.y, lo.z));
  f.grid.origin = Vec3f(float(w0.x() - 0.5 * dx), float(w0.y() - 0.5 * dx), float(w0.z() - 0.5 * dx));

  // Dense values: active voxels as stored, inactive ones +-background.
  f.phi.resize(f.grid.res, float(grid->background()));
  openvdb::FloatGrid::ConstAccessor acc = grid->getConstAccessor();
  for (int k = 0; k < f.grid.res.z; ++k)
    for (int j = 0; j < f.grid.res.y; ++j)
      for (int i = 0; i < f.grid.res.x; ++i) f.phi(i, j, k) = acc.getValue(openvdb::Coord(lo.x + i, lo.y + j, lo.z + k));
  f.active_voxels = int64_t(grid->activeVoxelCount());

  if (auto v = grid->getMetadata<openvdb::Int32Metadata>("frame")) f.meta.frame = v->value();
  if (auto v = grid->getMetadata<openvdb::DoubleMetadata>("time")) f.meta.time = v->value();
  if (auto v = grid->getMetadata<openvdb::StringMetadata>("scene_hash")) f.meta.scene_hash = v->value();
  if (auto v = grid->getMetadata<openvdb::StringMetadata>("version")) f.meta.version = v->value();
  return f;
}

// Index of attribute `name` of value type `type` in a leaf of grid "bubbles", checked
// to cover the leaf's points with one value each.
size_t bubble_attribute(const std::string& path, const pts::PointDataTree::LeafNodeType& leaf, const char* name,
                        const std::string& type) {
  const pts::AttributeSet& set = leaf.attributeSet();
  const size_t at = set.find(name);
  if (at == pts::AttributeSet::INVALID_POS)
    bad_file(path, std::string("point grid 'bubbles' has no attribute '") + name + "'");
  if (set.descriptor().valueType(at) != type)
    bad_file(path, std::string("attribute '") + name + "' of grid 'bubbles' is " + set.descriptor().valueType(at) +
                       ", not " + type);
  const pts::AttributeArray* array = set.getConst(at);
  if (!array || array->stride() != 1 || array->size() < leaf.pointCount())
    bad_file(path, std::string("attribute '") + name + "' of grid 'bubbles' does not hold one value per point");
  return at;
}

// Every point of grid "bubbles": world position, "pscale", "v" (leaf order, then the
// order within each leaf: deterministic for a given file).
std::vector<CachedBubble> read_bubbles(const std::string& path, const pts::PointDataGrid& grid) {
  std::vector<CachedBubble> out;
  const openvdb::math::Transform& xf = grid.transform();
  const std::string vec3f = openvdb::typeNameAsString<openvdb::Vec3f>(), real = openvdb::typeNameAsString<float>();
  try {
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
      leaf->validateOffsets();  // offsets increasing, arrays of equal length (throws ValueError)
      const size_t ip = bubble_attribute(path, *leaf, "P", vec3f);
      const size_t ir = bubble_attribute(path, *leaf, kRadiusAttr, real);
      const size_t iv = bubble_attribute(path, *leaf, kVelocityAttr, vec3f);
      pts::AttributeHandle<openvdb::Vec3f> p(leaf->constAttributeArray(ip));
      pts::AttributeHandle<float> r(leaf->constAttributeArray(ir));
      pts::AttributeHandle<openvdb::Vec3f> v(leaf->constAttributeArray(iv));
      for (auto it = leaf->beginIndexOn(); it; ++it) {
        const openvdb::Vec3d w = xf.indexToWorld(openvdb::Vec3d(p.get(*it)) + it.getCoord().asVec3d());
        const openvdb::Vec3f u = v.get(*it);
        out.push_back(
            CachedBubble{Vec3f(float(w.x()), float(w.y()), float(w.z())), r.get(*it), Vec3f(u.x(), u.y(), u.z())});
      }
    }
  } catch (const openvdb::Exception& e) {
    bad_file(path, std::string("grid 'bubbles' is not readable (") + e.what() + ")");
  }
  return out;
}

// The frame of a parsed file: "surface" required, "bubbles" read when present.
SurfaceFrame read_frame(const std::string& path, const openvdb::GridPtrVec& grids) {
  SurfaceFrame f = read_surface(path, grids);
  for (const openvdb::GridBase::Ptr& base : grids) {
    if (!base || base->getName() != kBubbleGridName) continue;
    pts::PointDataGrid::Ptr points = openvdb::gridPtrCast<pts::PointDataGrid>(base);
    if (!points) bad_file(path, "grid 'bubbles' is not a point grid (" + base->valueType() + ")");
    f.bubbles = read_bubbles(path, *points);
    break;
  }
  return f;
}

CacheGridInfo describe_grid(const openvdb::GridBase& grid) {
  CacheGridInfo info;
  info.name = grid.getName();
  info.value_type = grid.valueType();
  info.grid_class = openvdb::GridBase::gridClassToString(grid.getGridClass());
  info.voxel_size = grid.voxelSize()[0];
  info.active_voxels = int64_t(grid.activeVoxelCount());
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  info.empty = info.active_voxels == 0 || box.empty();
  if (!info.empty) {
    info.index_min = Vec3i(box.min().x(), box.min().y(), box.min().z());
    info.index_max = Vec3i(box.max().x(), box.max().y(), box.max().z());
    const openvdb::Vec3d a = grid.indexToWorld(box.min().asVec3d() - openvdb::Vec3d(0.5));
    const openvdb::Vec3d b = grid.indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5));
    info.world_min = Vec3f(float(std::min(a.x(), b.x())), float(std::min(a.y(), b.y())), float(std::min(a.z(), b.z())));
    info.world_max = Vec3f(float(std::max(a.x(), b.x())), float(std::max(a.y(), b.y())), float(std::max(a.z(), b.z())));
  }
  if (const auto* points = dynamic_cast<const pts::PointDataGrid*>(&grid)) {
    info.point_grid = true;
    info.points = int64_t(pts::pointCount(points->tree()));
    if (auto leaf = points->tree().cbeginLeaf()) {
      const pts::AttributeSet::Descriptor& d = leaf->attributeSet().descriptor();
      std::vector<std::pair<size_t, std::string>> names;
      for (const auto& [name, at] : d.map()) names.emplace_back(at, name);
      std::sort(names.begin(), names.end());
      for (const auto& [at, name] : names) info.attributes.push_back(name);
    }
  }
  return info;
}

}  // namespace

std::string frame_file_name(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d.vdb", frame);
  return buf;
}

void write_frame_vdb(const std::string& path, const GridDesc& g, const Array3f& phi,
                     std::span<const CachedBubble> bubbles, const FrameMeta& m) {
  write_frame(path, g, phi, &bubbles, m);
}

void write_surface_vdb(const std::string& path, const GridDesc& g, const Array3f& phi, const FrameMeta& m) {
  write_frame(path, g, phi, nullptr, m);
}

SurfaceFrame read_surface_vdb(const std::string& path) {
  const openvdb::GridPtrVecPtr grids = parse_checked(path);
  return read_frame(path, *grids);
}

CacheFileInfo read_cache_file_info(const std::string& path) {
  const openvdb::GridPtrVecPtr grids = parse_checked(path);
  CacheFileInfo info;
  info.frame = read_frame(path, *grids);
  for (const openvdb::GridBase::Ptr& base : *grids)
    if (base) info.grids.push_back(describe_grid(*base));
  return info;
}

}  // namespace bubbles
