// Reads our cache files with OpenVDB's own API: the oracle is the file format, not our
// reader, so a writer/reader pair that agree on a wrong layout is still caught.
#include <cmath>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <gtest/gtest.h>
#include "sim/io/vdb_cache.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::TestDir;

TEST(VdbFileFormat, SurfaceIsALevelSetGridWithCellCentredVoxels) {
  TestDir dir;
  const GridDesc g{Vec3i(20, 18, 12), 0.04f, Vec3f(1.0f, -0.5f, 0.25f)};
  const Vec3f c(1.4f, -0.14f, 0.49f);
  const float r = 0.2f;
  Array3f phi(g.res);
  int64_t band_count = 0;
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) {
        phi(i, j, k) = length(g.cell_center(i, j, k) - c) - r;
        if (std::fabs(phi(i, j, k)) < 3.0f * g.dx) ++band_count;
      }
  write_surface_vdb(dir / "f.vdb", g, phi, FrameMeta{3, 0.125, "cafe", "9.9.9"});

  openvdb::initialize();
  openvdb::io::File file(dir / "f.vdb");
  file.open();
  openvdb::GridBase::Ptr base = file.readGrid("surface");
  file.close();
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  ASSERT_TRUE(grid) << "grid 'surface' is not a FloatGrid";
  EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_FLOAT_EQ(grid->background(), 3.0f * g.dx);
  EXPECT_EQ(int64_t(grid->activeVoxelCount()), band_count);

  // Voxel size dx; index (i,j,k) maps to the centre of cell (i,j,k). Tolerance: float
  // rounding of world coordinates of ~1 m (1e-7) amplified by the index (<= 20): 1e-5 m.
  EXPECT_NEAR(grid->voxelSize()[0], g.dx, 1e-7);
  for (const openvdb::Coord ijk : {openvdb::Coord(0, 0, 0), openvdb::Coord(19, 17, 11), openvdb::Coord(5, 9, 2)}) {
    const openvdb::Vec3d w = grid->indexToWorld(ijk);
    const Vec3f expect = g.cell_center(ijk.x(), ijk.y(), ijk.z());
    EXPECT_NEAR(w.x(), expect.x, 1e-5);
    EXPECT_NEAR(w.y(), expect.y, 1e-5);
    EXPECT_NEAR(w.z(), expect.z, 1e-5);
  }
  // A band voxel holds the level-set value at that cell centre.
  const openvdb::Coord near_surface(int((c.x - g.origin.x) / g.dx + 5), int((c.y - g.origin.y) / g.dx), int((c.z - g.origin.z) / g.dx));
  ASSERT_TRUE(grid->tree().isValueOn(near_surface));
  EXPECT_EQ(grid->tree().getValue(near_surface), phi(near_surface.x(), near_surface.y(), near_surface.z()));

  EXPECT_EQ(grid->metaValue<int32_t>("frame"), 3);
  EXPECT_EQ(grid->metaValue<double>("time"), 0.125);
  EXPECT_EQ(grid->metaValue<std::string>("scene_hash"), "cafe");
  EXPECT_EQ(grid->metaValue<std::string>("version"), "9.9.9");
}

// A level set written by another tool (plain OpenVDB: no digest, file-level metadata,
// an extra grid before ours) passes the framing check of foreign files and reads back.
TEST(VdbFileFormat, AnotherToolsLevelSetReadsBack) {
  TestDir dir;
  openvdb::initialize();
  openvdb::FloatGrid::Ptr sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(0.3f, openvdb::Vec3f(0.5f), 0.05f);
  sphere->setName("surface");
  openvdb::FloatGrid::Ptr other = openvdb::FloatGrid::create(1.0f);
  other->setName("density");
  other->tree().setValue(openvdb::Coord(1, 2, 3), 0.5f);
  openvdb::MetaMap meta;
  meta.insertMeta("creator", openvdb::StringMetadata("another tool"));
  openvdb::io::File out(dir / "other.vdb");
  out.write({other, sphere}, meta);
  out.close();
  const SurfaceFrame f = read_surface_vdb(dir / "other.vdb");
  EXPECT_EQ(f.active_voxels, int64_t(sphere->activeVoxelCount()));
  EXPECT_NEAR(f.grid.dx, 0.05f, 1e-7f);
  EXPECT_TRUE(f.bubbles.empty());
}

}  // namespace
}  // namespace bubbles
