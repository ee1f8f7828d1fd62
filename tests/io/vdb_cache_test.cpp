#include "sim/io/vdb_cache.h"

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <gtest/gtest.h>
#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/scene/shapes.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::TestDir;
using testing::read_all;

// A sphere's exact signed distance sampled at cell centres: a level set with a deep
// interior (radius 7 cells > 3-cell band) so both inactive signs occur.
Array3f sphere_phi(const GridDesc& g, Vec3f c, float r) {
  Array3f phi(g.res);
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) phi(i, j, k) = length(g.cell_center(i, j, k) - c) - r;
  return phi;
}

GridDesc odd_grid() { return GridDesc{Vec3i(24, 20, 16), 0.05f, Vec3f(-0.3f, 0.1f, 0.2f)}; }

FrameMeta some_meta() { return FrameMeta{7, 0.291666, "a1b2c3d4e5f60718", "0.1.0"}; }

void expect_round_trip(const GridDesc& g, const Array3f& phi, const std::string& path) {
  write_surface_vdb(path, g, phi, some_meta());
  const SurfaceFrame f = read_surface_vdb(path);
  ASSERT_EQ(f.grid.res, g.res);
  EXPECT_EQ(f.grid.dx, g.dx);
  // Origin goes through OpenVDB's double transform (voxel size, translation): equal to
  // float rounding of values ~0.3 m, i.e. a few 1e-8 m; 1e-6 m leaves room.
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(f.grid.origin[a], g.origin[a], 1e-6f) << "axis " << a;
  const float band = kSurfaceBandCells * g.dx;
  int64_t in_band = 0;
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) {
        const float v = phi(i, j, k), r = f.phi(i, j, k);
        if (std::fabs(v) < band) {
          ++in_band;
          // Stored as 32-bit floats with lossless (blosc) compression: bit-exact; the
          // stated bound is one float ulp of the value to allow any exact re-encoding.
          EXPECT_NEAR(r, v, std::fabs(v) * 1.2e-7f) << i << "," << j << "," << k;
        } else {
          // Off the band the level set reads as +-background with the right sign.
          EXPECT_EQ(r, v < 0 ? -band : band) << i << "," << j << "," << k << " phi " << v;
        }
      }
  EXPECT_EQ(f.active_voxels, in_band);
  EXPECT_EQ(f.meta.frame, 7);
  EXPECT_EQ(f.meta.time, 0.291666);
  EXPECT_EQ(f.meta.scene_hash, "a1b2c3d4e5f60718");
  EXPECT_EQ(f.meta.version, "0.1.0");
}

TEST(VdbCache, RoundTripKeepsBandValuesSignsTransformAndMeta) {
  TestDir dir;
  const GridDesc g = odd_grid();
  expect_round_trip(g, sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f), dir / "0007.vdb");
}

TEST(VdbCache, RoundTripOfAOneCellSlab) {
  // 2D benchmark scenes run on res.z == 1.
  TestDir dir;
  const GridDesc g{Vec3i(32, 24, 1), 0.03125f, Vec3f(0.0f, 0.0f, 0.0f)};
  expect_round_trip(g, sphere_phi(g, Vec3f(0.5f, 0.4f, 0.015625f), 0.2f), dir / "slab.vdb");
}

TEST(VdbCache, WriteLeavesOnlyTheFinalFile) {
  TestDir dir;
  const GridDesc g = odd_grid();
  write_surface_vdb(dir / "0001.vdb", g, sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f), some_meta());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(e.path().filename(), "0001.vdb");
  }
  EXPECT_EQ(files, 1);
}

TEST(VdbCache, FrameFileNamesHaveFourDigits) {
  EXPECT_EQ(frame_file_name(1), "0001.vdb");
  EXPECT_EQ(frame_file_name(48), "0048.vdb");
  EXPECT_EQ(frame_file_name(12345), "12345.vdb");
}

// Reading `path` must throw InputError whose message names the file.
void expect_input_error_naming(const std::string& path) {
  try {
    (void)read_surface_vdb(path);
    FAIL() << "expected InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(VdbCache, MissingFileIsAnInputErrorNamingIt) {
  TestDir dir;
  expect_input_error_naming(dir / "nope.vdb");
}

TEST(VdbCache, GarbageAndEmptyFilesAreInputErrors) {
  TestDir dir;
  { std::ofstream(dir / "garbage.vdb") << "this is not a vdb file at all, just text\n"; }
  { std::ofstream(dir / "empty.vdb"); }
  expect_input_error_naming(dir / "garbage.vdb");
  expect_input_error_naming(dir / "empty.vdb");
}

TEST(VdbCache, EveryTruncationIsAnInputError) {
  TestDir dir;
  const GridDesc g = odd_grid();
  write_surface_vdb(dir / "full.vdb", g, sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f), some_meta());
  const std::string bytes = read_all(dir / "full.vdb");
  ASSERT_GT(bytes.size(), 1000u);
  // Cut the file every 5 bytes through its first 600 (header, file and grid metadata)
  // and at 40 places spread over the rest (topology, leaf buffers, the last byte):
  // each cut must be detected, none may read as valid or crash the reader.
  std::vector<size_t> keeps;
  for (size_t keep = 0; keep < 600; keep += 5) keeps.push_back(keep);
  for (int n = 1; n < 40; ++n) keeps.push_back(bytes.size() * size_t(n) / 40);
  keeps.push_back(bytes.size() - 1);
  for (const size_t keep : keeps) {
    const std::string cut = dir / "cut.vdb";
    { std::ofstream(cut, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(keep)); }
    SCOPED_TRACE("kept " + std::to_string(keep) + " of " + std::to_string(bytes.size()) + " bytes");
    expect_input_error_naming(cut);
  }
}

TEST(VdbCache, FlippedBytesAnywhereAreInputErrors) {
  TestDir dir;
  const GridDesc g = odd_grid();
  write_surface_vdb(dir / "full.vdb", g, sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f), some_meta());
  const std::string good = read_all(dir / "full.vdb");
  // One flipped byte in the magic number, the header, the middle and the last byte.
  for (const size_t at : {size_t(0), size_t(20), good.size() / 2, good.size() - 1}) {
    std::string bytes = good;
    bytes[at] = char(bytes[at] ^ 0x5a);
    { std::ofstream(dir / "bad.vdb", std::ios::binary | std::ios::trunc) << bytes; }
    SCOPED_TRACE("flipped byte " + std::to_string(at));
    expect_input_error_naming(dir / "bad.vdb");
  }
}

}  // namespace
}  // namespace bubbles

namespace bubbles {
namespace {

TEST(VdbCache, FramesWithoutASurfaceKeepTheirSign) {
  // All water (phi < -3 dx everywhere) and all air: no band voxel to take a sign from.
  testing::TestDir dir;
  const GridDesc g{Vec3i(10, 9, 8), 0.1f, Vec3f(0.0f, 0.0f, 0.0f)};
  for (const float value : {-5.0f, 5.0f}) {
    write_surface_vdb(dir / "flat.vdb", g, Array3f(g.res, value), FrameMeta{1, 0.0, "h", "v"});
    const SurfaceFrame f = read_surface_vdb(dir / "flat.vdb");
    EXPECT_EQ(f.active_voxels, 0);
    const float expect = value < 0 ? -3.0f * g.dx : 3.0f * g.dx;
    for (size_t n = 0; n < f.phi.count(); ++n) ASSERT_EQ(f.phi[n], expect) << "value " << value << " at " << n;
  }
}

}  // namespace
}  // namespace bubbles

namespace bubbles {
namespace {

TEST(VdbCache, RoundTripOfWaterTouchingTheDomainWalls) {
  // A dam-break column: the water box runs out through three walls, so the band does
  // not close inside the domain and the interior sign must still come back right.
  testing::TestDir dir;
  const GridDesc g{Vec3i(40, 24, 20), 0.025f, Vec3f(0.0f, 0.0f, 0.0f)};
  const Shape column = Shape::box(Vec3f(-1.0f, -1.0f, -1.0f), Vec3f(0.2f, 0.4f, 2.0f));
  Array3f phi(g.res);
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) phi(i, j, k) = column.sdf(g.cell_center(i, j, k));
  expect_round_trip(g, phi, dir / "column.vdb");
}

}  // namespace
}  // namespace bubbles

// Bubbles in the cache: the point grid "bubbles" (issue 7, "Caches" and "Bad input").
namespace bubbles {
namespace {

// `n` bubbles with random positions over the domain of `g` and a cell beyond it on every
// side (escaped bubbles are cached too), radii 0.5-5 mm, velocities up to 1 m/s.
std::vector<CachedBubble> random_bubbles(const GridDesc& g, int n, uint64_t seed) {
  Pcg32 rng(seed, 1);
  const Vec3f lo = g.origin - Vec3f(g.dx);
  const Vec3f hi = g.origin + Vec3f(float(g.res.x), float(g.res.y), float(g.res.z)) * g.dx + Vec3f(g.dx);
  std::vector<CachedBubble> out(static_cast<size_t>(n));
  for (CachedBubble& b : out) {
    b.position = Vec3f(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z));
    b.radius = rng.uniform(0.0005f, 0.005f);
    b.velocity = Vec3f(rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f));
  }
  return out;
}

// Radius and velocity come back bit-exact, so they order both lists the same way.
bool by_attributes(const CachedBubble& a, const CachedBubble& b) {
  return std::tie(a.radius, a.velocity.x, a.velocity.y, a.velocity.z) <
         std::tie(b.radius, b.velocity.x, b.velocity.y, b.velocity.z);
}

// Position tolerance of the cache (m). OpenVDB stores a point as its voxel plus a
// voxel-local offset in [-0.5, 0.5] voxels, a 32-bit float (NullCodec: no
// quantisation); reading adds the two in double and rounds to float. So the error is
// at most half a float ulp of the offset (2^-25 voxel) plus half a float ulp of the
// world coordinate: bound = 2^-24 dx + 2^-23 |x| (twice each half-ulp for headroom).
// Measured on the 10 000-bubble round trip below (test property max_position_error_m):
// 9.3e-10 m = 1.9e-8 dx (dx 0.05 m, |x| < 1.3 m); most coordinates come back bit-exact
// (the final rounding to float undoes the offset's), the largest errors are near x = 0.
float position_tolerance(float x, float dx) { return dx * 0x1p-24f + std::fabs(x) * 0x1p-23f; }

void expect_bubble_round_trip(int n) {
  TestDir dir;
  const GridDesc g = odd_grid();
  const Array3f phi = sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f);
  std::vector<CachedBubble> written = random_bubbles(g, n, 42 + uint64_t(n));
  write_frame_vdb(dir / "f.vdb", g, phi, written, some_meta());
  SurfaceFrame f = read_surface_vdb(dir / "f.vdb");
  // The level set and metadata are those write_surface_vdb would write.
  EXPECT_EQ(f.grid.res, g.res);
  EXPECT_EQ(f.meta.frame, 7);
  EXPECT_EQ(f.meta.scene_hash, "a1b2c3d4e5f60718");
  for (size_t c = 0; c < phi.count(); ++c) {
    if (std::fabs(phi[c]) < kSurfaceBandCells * g.dx) {
      ASSERT_EQ(f.phi[c], phi[c]) << c;
    }
  }

  ASSERT_EQ(f.bubbles.size(), written.size());
  std::sort(written.begin(), written.end(), by_attributes);
  std::sort(f.bubbles.begin(), f.bubbles.end(), by_attributes);
  float worst = 0;
  for (size_t i = 0; i < written.size(); ++i) {
    const CachedBubble &w = written[i], &r = f.bubbles[i];
    if (i > 0) {
      ASSERT_TRUE(by_attributes(written[i - 1], w)) << "test data: radius and velocity must be unique";
    }
    ASSERT_EQ(r.radius, w.radius) << i;  // pscale: 32-bit float, no codec: exact
    ASSERT_EQ(r.velocity, w.velocity) << i;
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(r.position[a], w.position[a], position_tolerance(w.position[a], g.dx)) << i << " axis " << a;
      worst = std::max(worst, std::fabs(r.position[a] - w.position[a]));
    }
  }
  char measured[32];
  std::snprintf(measured, sizeof measured, "%.3g", double(worst));
  ::testing::Test::RecordProperty("max_position_error_m", measured);
}

TEST(VdbCacheBubbles, NoBubblesRoundTripAsAnEmptyPointGrid) { expect_bubble_round_trip(0); }
TEST(VdbCacheBubbles, OneBubbleRoundTripsItsPositionRadiusAndVelocity) { expect_bubble_round_trip(1); }
TEST(VdbCacheBubbles, TenThousandBubblesRoundTripEachWithItsOwnAttributes) { expect_bubble_round_trip(10000); }

TEST(VdbCacheBubbles, EmptyListWritesAnEmptyBubblesGridAndSurfaceOnlyFilesHaveNone) {
  TestDir dir;
  const GridDesc g = odd_grid();
  const Array3f phi = sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f);
  write_frame_vdb(dir / "empty.vdb", g, phi, {}, some_meta());
  const CacheFileInfo info = read_cache_file_info(dir / "empty.vdb");
  ASSERT_EQ(info.grids.size(), 2u);
  EXPECT_EQ(info.grids[0].name, "surface");
  EXPECT_EQ(info.grids[0].grid_class, "level set");
  EXPECT_EQ(info.grids[1].name, "bubbles");
  EXPECT_TRUE(info.grids[1].point_grid);
  EXPECT_EQ(info.grids[1].points, 0);
  EXPECT_TRUE(info.grids[1].empty);
  EXPECT_TRUE(info.frame.bubbles.empty());

  write_surface_vdb(dir / "surface.vdb", g, phi, some_meta());
  const CacheFileInfo only = read_cache_file_info(dir / "surface.vdb");
  ASSERT_EQ(only.grids.size(), 1u);
  EXPECT_EQ(only.grids[0].name, "surface");
  EXPECT_TRUE(only.frame.bubbles.empty());
}

TEST(VdbCacheBubbles, GridInfoCountsPointsAndAttributesAndBoundsTheBand) {
  TestDir dir;
  const GridDesc g = odd_grid();
  const Array3f phi = sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f);
  write_frame_vdb(dir / "f.vdb", g, phi, random_bubbles(g, 300, 7), some_meta());
  const CacheFileInfo info = read_cache_file_info(dir / "f.vdb");
  ASSERT_EQ(info.grids.size(), 2u);
  // Oracle for "surface": the index box of the cells the test puts in the band.
  Vec3i lo(1 << 30, 1 << 30, 1 << 30), hi(-1, -1, -1);
  int64_t band = 0;
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i)
        if (std::fabs(phi(i, j, k)) < kSurfaceBandCells * g.dx) {
          ++band;
          lo = Vec3i(std::min(lo.x, i), std::min(lo.y, j), std::min(lo.z, k));
          hi = Vec3i(std::max(hi.x, i), std::max(hi.y, j), std::max(hi.z, k));
        }
  const CacheGridInfo& s = info.grids[0];
  EXPECT_EQ(s.active_voxels, band);
  EXPECT_FALSE(s.point_grid);
  EXPECT_EQ(s.index_min, lo);
  EXPECT_EQ(s.index_max, hi);
  // World box: faces of the end cells; float rounding of ~1 m values: 1e-6 m.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(s.world_min[a], g.origin[a] + float(lo[a]) * g.dx, 1e-6f) << a;
    EXPECT_NEAR(s.world_max[a], g.origin[a] + float(hi[a] + 1) * g.dx, 1e-6f) << a;
  }
  EXPECT_NEAR(s.voxel_size, g.dx, 1e-9);  // dx (float) as OpenVDB's double: exact up to the float
  const CacheGridInfo& b = info.grids[1];
  EXPECT_TRUE(b.point_grid);
  EXPECT_EQ(b.points, 300);
  EXPECT_EQ(b.attributes, (std::vector<std::string>{"P", "pscale", "v"}));
  EXPECT_NEAR(b.voxel_size, g.dx, 1e-9);
  EXPECT_EQ(info.frame.bubbles.size(), 300u);
}

// A bubble grid of a valid frame, then the file written with `bytes` instead.
std::string frame_with_bubbles_bytes(const TestDir& dir) {
  const GridDesc g = odd_grid();
  write_frame_vdb(dir / "full.vdb", g, sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f), random_bubbles(g, 2000, 3),
                  some_meta());
  return read_all(dir / "full.vdb");
}

TEST(VdbCacheBubbles, TruncatedOrFlippedFilesWithBubblesAreInputErrors) {
  TestDir dir;
  const std::string bytes = frame_with_bubbles_bytes(dir);
  ASSERT_GT(bytes.size(), 20000u);
  // The point grid follows the level set: cuts and flips spread over the whole file,
  // more of them in its second half.
  const std::string cut = dir / "cut.vdb";
  for (int n = 1; n < 60; ++n) {
    const size_t half = bytes.size() / 2;
    const size_t keep = n < 20 ? bytes.size() * size_t(n) / 40 : half + half * size_t(n - 20) / 40;
    { std::ofstream(cut, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(keep)); }
    SCOPED_TRACE("kept " + std::to_string(keep) + " of " + std::to_string(bytes.size()) + " bytes");
    expect_input_error_naming(cut);
  }
  for (int n = 1; n < 20; ++n) {
    std::string bad = bytes;
    const size_t at = bytes.size() / 2 + (bytes.size() / 2 - 1) * size_t(n) / 19;
    bad[at] = char(bad[at] ^ 0x21);
    { std::ofstream(cut, std::ios::binary | std::ios::trunc) << bad; }
    SCOPED_TRACE("flipped byte " + std::to_string(at));
    expect_input_error_naming(cut);
  }
}

// A copy of `bytes` with its one occurrence of `from` replaced by `to` (same length),
// and its digest tag defaced: the file then reads as another tool's (no digest check),
// so the reader's own checks of the point grid are what stands between it and the data.
std::string edited(std::string bytes, const std::string& from, const std::string& to) {
  EXPECT_EQ(from.size(), to.size());
  const size_t at = bytes.find(from);
  EXPECT_NE(at, std::string::npos) << "no " << from;
  EXPECT_EQ(bytes.find(from, at + 1), std::string::npos) << from << " occurs twice";
  if (at != std::string::npos) bytes.replace(at, from.size(), to);
  const size_t tag = bytes.find("fnv1a64:");
  EXPECT_NE(tag, std::string::npos);
  if (tag != std::string::npos) bytes.replace(tag, 8, "nodigest");
  return bytes;
}

// Reading must fail with an InputError naming the file and `what`.
void expect_input_error_naming_both(const std::string& path, const std::string& what) {
  try {
    (void)read_surface_vdb(path);
    FAIL() << "expected InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(VdbCacheBubbles, BubbleGridWithoutPscaleOrVIsAnInputErrorNamingTheAttribute) {
  TestDir dir;
  const std::string bytes = frame_with_bubbles_bytes(dir);
  // The control: defacing only the digest leaves a readable file.
  { std::ofstream(dir / "nodigest.vdb", std::ios::binary) << edited(bytes, "bubbles_digest", "bubbles_digesT"); }
  EXPECT_EQ(read_surface_vdb(dir / "nodigest.vdb").bubbles.size(), 2000u);
  // Attribute names are length-prefixed strings (uint32 little endian) in the grid's
  // attribute descriptor: renaming one removes that attribute from the file.
  const std::string n6("\x06\x00\x00\x00", 4), n1("\x01\x00\x00\x00", 4);
  { std::ofstream(dir / "no_pscale.vdb", std::ios::binary) << edited(bytes, n6 + "pscale", n6 + "radius"); }
  expect_input_error_naming_both(dir / "no_pscale.vdb", "no attribute 'pscale'");
  { std::ofstream(dir / "no_v.vdb", std::ios::binary) << edited(bytes, n1 + "v", n1 + "w"); }
  expect_input_error_naming_both(dir / "no_v.vdb", "no attribute 'v'");
}

// The path of `name` on PATH, or "" when it is not installed.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::string candidate = (d.empty() ? "." : d) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

TEST(VdbCacheBubbles, VdbPrintOfOpenVdbToolsListsSurfaceAndBubbles) {
  const std::string vdb_print = find_on_path("vdb_print");
  if (vdb_print.empty()) GTEST_SKIP() << "vdb_print is not installed (Debian: apt-get install libopenvdb-tools)";
  TestDir dir;
  const GridDesc g = odd_grid();
  write_frame_vdb(dir / "f.vdb", g, sphere_phi(g, Vec3f(0.3f, 0.6f, 0.6f), 0.35f), random_bubbles(g, 25, 5), some_meta());
  const std::string out = dir / "vdb_print.txt";
  const int status = std::system(("'" + vdb_print + "' -l '" + (dir / "f.vdb") + "' >'" + out + "' 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_all(out);
  const std::string listing = read_all(out);
  EXPECT_NE(listing.find("surface"), std::string::npos) << listing;
  EXPECT_NE(listing.find("bubbles"), std::string::npos) << listing;
  EXPECT_NE(listing.find("ptdataidx"), std::string::npos) << listing;  // the point grid's value type
  // The long listing prints each grid's metadata: frame metadata on both grids.
  int hashes = 0;
  for (size_t at = listing.find("scene_hash: a1b2c3d4e5f60718"); at != std::string::npos;
       at = listing.find("scene_hash: a1b2c3d4e5f60718", at + 1))
    ++hashes;
  EXPECT_EQ(hashes, 2) << listing;
}

}  // namespace
}  // namespace bubbles
