// `bubbles info CACHE.vdb [--json]` and `bubbles render DIR` of a cache with bubbles: runs
// the built binary on files the test writes with write_frame_vdb, so every expected
// value comes from the test's own data.
#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "sim/io/vdb_cache.h"
#include "run_bubbles.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::TestDir;
using testing::read_all;
using testing::Result;
using testing::contains;
using testing::run_bubbles;

// A 20 x 16 x 12 domain with a sphere of water (radius 5 cells: band and interior).
const GridDesc kGrid{Vec3i(20, 16, 12), 0.05f, Vec3f(-0.5f, 0.0f, 0.25f)};
const Vec3f kCentre(0.0f, 0.4f, 0.55f);
constexpr float kRadius = 0.25f;

Array3f sphere_phi() {
  Array3f phi(kGrid.res);
  for (int k = 0; k < kGrid.res.z; ++k)
    for (int j = 0; j < kGrid.res.y; ++j)
      for (int i = 0; i < kGrid.res.x; ++i) phi(i, j, k) = length(kGrid.cell_center(i, j, k) - kCentre) - kRadius;
  return phi;
}

// Four bubbles with radii and speeds chosen exact in float: |v| = 5, 13, 0, 1 m/s.
std::vector<CachedBubble> four_bubbles() {
  return {CachedBubble{Vec3f(0.0f, 0.4f, 0.55f), 0.002f, Vec3f(3.0f, 4.0f, 0.0f)},
          CachedBubble{Vec3f(0.05f, 0.35f, 0.5f), 0.004f, Vec3f(0.0f, -5.0f, 12.0f)},
          CachedBubble{Vec3f(-0.1f, 0.45f, 0.6f), 0.001f, Vec3f(0.0f, 0.0f, 0.0f)},
          CachedBubble{Vec3f(0.1f, 0.3f, 0.4f), 0.003f, Vec3f(0.0f, 1.0f, 0.0f)}};
}

const FrameMeta kMeta{12, 0.5, "0123456789abcdef", "9.8.7"};

// The band cells of sphere_phi(): count and index box (the oracle for "surface").
struct Band {
  int64_t voxels = 0;
  Vec3i lo{1 << 30, 1 << 30, 1 << 30}, hi{-1, -1, -1};
};
Band band_of(const Array3f& phi) {
  Band b;
  for (int k = 0; k < kGrid.res.z; ++k)
    for (int j = 0; j < kGrid.res.y; ++j)
      for (int i = 0; i < kGrid.res.x; ++i)
        if (std::fabs(phi(i, j, k)) < kSurfaceBandCells * kGrid.dx) {
          ++b.voxels;
          b.lo = Vec3i(std::min(b.lo.x, i), std::min(b.lo.y, j), std::min(b.lo.z, k));
          b.hi = Vec3i(std::max(b.hi.x, i), std::max(b.hi.y, j), std::max(b.hi.z, k));
        }
  return b;
}

TEST(Info, JsonListsBothGridsBandBubbleStatisticsAndMetadata) {
  TestDir dir;
  const Array3f phi = sphere_phi();
  write_frame_vdb(dir / "0012.vdb", kGrid, phi, four_bubbles(), kMeta);
  const Result r = run_bubbles(dir, "info 0012.vdb --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // exactly one object
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("frame"), 12);
  EXPECT_EQ(j.at("time").get<double>(), 0.5);
  EXPECT_EQ(j.at("scene_hash"), "0123456789abcdef");
  EXPECT_EQ(j.at("version"), "9.8.7");
  EXPECT_EQ(j.at("domain").at("res"), nlohmann::json::array({20, 16, 12}));
  // JSON numbers print floats at round-trip precision: compare to float rounding of
  // values ~1 m, 1e-6 m.
  EXPECT_NEAR(j.at("domain").at("dx").get<double>(), 0.05, 1e-7);
  EXPECT_NEAR(j.at("domain").at("min")[0].get<double>(), -0.5, 1e-6);
  EXPECT_NEAR(j.at("domain").at("max")[2].get<double>(), 0.25 + 12 * 0.05, 1e-6);

  const nlohmann::json& grids = j.at("grids");
  ASSERT_EQ(grids.size(), 2u);
  const Band band = band_of(phi);
  const nlohmann::json& s = grids[0];
  EXPECT_EQ(s.at("name"), "surface");
  EXPECT_EQ(s.at("class"), "level set");
  EXPECT_EQ(s.at("type"), "float");
  EXPECT_EQ(s.at("active_voxels").get<int64_t>(), band.voxels);
  EXPECT_NEAR(s.at("voxel_size").get<double>(), 0.05, 1e-7);
  EXPECT_EQ(s.at("bbox").at("index_min"), nlohmann::json::array({band.lo.x, band.lo.y, band.lo.z}));
  EXPECT_EQ(s.at("bbox").at("index_max"), nlohmann::json::array({band.hi.x, band.hi.y, band.hi.z}));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(s.at("bbox").at("world_min")[a].get<double>(), kGrid.origin[a] + band.lo[a] * 0.05, 1e-6) << a;
    EXPECT_NEAR(s.at("bbox").at("world_max")[a].get<double>(), kGrid.origin[a] + (band.hi[a] + 1) * 0.05, 1e-6) << a;
  }
  const nlohmann::json& p = grids[1];
  EXPECT_EQ(p.at("name"), "bubbles");
  EXPECT_EQ(p.at("points"), 4);
  EXPECT_EQ(p.at("attributes"), nlohmann::json::array({"P", "pscale", "v"}));
  EXPECT_TRUE(contains(p.at("type").get<std::string>(), "ptdataidx")) << p.at("type");
  EXPECT_EQ(j.at("surface").at("active_voxels").get<int64_t>(), band.voxels);

  // Bubble statistics: pscale and v are stored exactly, so these are the test's floats
  // (the mean of four floats in double: exact to 1e-15 relative).
  const nlohmann::json& b = j.at("bubbles");
  EXPECT_EQ(b.at("count"), 4);
  // (min and max are stored floats: they must read back as those floats)
  EXPECT_EQ(float(b.at("radius").at("min").get<double>()), 0.001f);
  EXPECT_EQ(float(b.at("radius").at("max").get<double>()), 0.004f);
  const double mean = (double(0.002f) + double(0.004f) + double(0.001f) + double(0.003f)) / 4.0;
  EXPECT_NEAR(b.at("radius").at("mean").get<double>(), mean, 1e-15 * mean);
  EXPECT_EQ(b.at("max_speed").get<double>(), 13.0);
}

TEST(Info, TextNamesGridsCountsAndMetadata) {
  TestDir dir;
  write_frame_vdb(dir / "f.vdb", kGrid, sphere_phi(), four_bubbles(), kMeta);
  const Result r = run_bubbles(dir, "info f.vdb");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string part :
       {"surface: float, class level set", "bubbles: ptdataidx", "4 points, attributes P, pscale, v", "frame: 12",
        "scene_hash: 0123456789abcdef", "version: 9.8.7", "bubbles: 4", "max |v|: 13 m/s",
        "min 0.001, mean 0.0025, max 0.004 m", "20 x 16 x 12 cells"})
    EXPECT_TRUE(contains(r.out, part)) << "missing '" << part << "' in\n" << r.out;
  EXPECT_TRUE(contains(r.out, std::to_string(band_of(sphere_phi()).voxels) + " active voxels")) << r.out;
}

TEST(Info, FrameWithoutBubblesShowsAnEmptyPointGrid) {
  TestDir dir;
  write_frame_vdb(dir / "f.vdb", kGrid, sphere_phi(), {}, kMeta);
  const Result r = run_bubbles(dir, "info f.vdb --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("grids").size(), 2u);
  EXPECT_EQ(j.at("grids")[1].at("points"), 0);
  EXPECT_TRUE(j.at("grids")[1].at("bbox").is_null());
  EXPECT_EQ(j.at("bubbles").at("count"), 0);
  EXPECT_TRUE(j.at("bubbles").at("radius").is_null());
}

TEST(Info, MissingGarbageOrTruncatedFilesExitTwoNamingTheFile) {
  TestDir dir;
  const Result missing = run_bubbles(dir, "info no_such_frame.vdb");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "no_such_frame.vdb")) << missing.err;
  EXPECT_TRUE(missing.out.empty()) << missing.out;

  { std::ofstream(dir / "garbage.vdb") << "not a vdb file\n"; }
  const Result garbage = run_bubbles(dir, "info garbage.vdb --json");
  EXPECT_EQ(garbage.exit_code, 2);
  EXPECT_TRUE(contains(garbage.err, "garbage.vdb")) << garbage.err;

  write_frame_vdb(dir / "full.vdb", kGrid, sphere_phi(), four_bubbles(), kMeta);
  const std::string bytes = read_all(dir / "full.vdb");
  { std::ofstream(dir / "cut.vdb", std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() - 10)); }
  const Result cut = run_bubbles(dir, "info cut.vdb");
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_TRUE(contains(cut.err, "cut.vdb")) << cut.err;

  EXPECT_EQ(run_bubbles(dir, "info").exit_code, 2);  // CACHE is required
}

// A 3D 12^3 pool with tiny render settings (as in cli_test.cpp).
const char* kTinyRenderScene = R"(
[scene]
name = "tiny-render"
seed = 5
[domain]
min = [0.0, 0.0, 0.0]
max = [0.12, 0.12, 0.12]
cells = 12
[[water]]
shape = "box"
min = [0.02, 0.02, 0.02]
max = [0.10, 0.07, 0.10]
[render]
width = 24
height = 16
spp = 1
[output]
frames = 1
fps = 24.0
)";

// `render DIR` draws what the cache holds: a frame rewritten with three bubbles renders
// with three bubbles (render.json counts the bubbles of each frame).
TEST(Info, RenderOfARunFolderDrawsTheCachedBubbles) {
  TestDir dir;
  { std::ofstream(dir / "pool.toml") << kTinyRenderScene; }
  const Result sim = run_bubbles(dir, "simulate pool.toml -o out --quiet");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::string frame = dir / "out/cache/0001.vdb";
  const SurfaceFrame f = read_surface_vdb(frame);
  const std::vector<CachedBubble> three = {CachedBubble{Vec3f(0.05f, 0.04f, 0.06f), 0.004f, Vec3f()},
                                           CachedBubble{Vec3f(0.07f, 0.03f, 0.05f), 0.003f, Vec3f()},
                                           CachedBubble{Vec3f(0.06f, 0.05f, 0.07f), 0.002f, Vec3f(0.0f, 0.2f, 0.0f)}};
  write_frame_vdb(frame, f.grid, f.phi, three, f.meta);
  const Result info = run_bubbles(dir, "info out/cache/0001.vdb --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out).at("bubbles").at("count"), 3);

  const Result r = run_bubbles(dir, "render out -o img --no-exr --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json rec = nlohmann::json::parse(read_all(dir / "img/render.json"));
  ASSERT_EQ(rec.at("frames").size(), 1u);
  EXPECT_EQ(rec.at("frames")[0].at("bubbles"), 3);
}

}  // namespace
}  // namespace bubbles
