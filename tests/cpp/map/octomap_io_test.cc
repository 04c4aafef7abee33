#include "dexplore/map/octomap_io.h"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dexplore/common/rng.h"

namespace dexplore {
namespace {

namespace fs = std::filesystem;

class OctomapIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "dexplore_octomap_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  static OccupancyGrid RandomGrid(int w, int h, double res, const Eigen::Vector2d& origin, Rng& rng) {
    GridGeometry g;
    g.width = w;
    g.height = h;
    g.resolution = res;
    g.origin = origin;
    OccupancyGrid grid(g);
    for (int i = 0; i < g.size(); ++i) grid.Set(i, static_cast<Cell>(rng.UniformInt(3)));
    return grid;
  }

  // The imported state at every original cell centre; unknown outside the import.
  static void ExpectSameCells(const OccupancyGrid& original, const OccupancyGrid& imported) {
    const GridGeometry& g = original.geometry();
    const GridGeometry& h = imported.geometry();
    for (int i = 0; i < g.size(); ++i) {
      const Eigen::Vector2d p = g.CellCenter(i);
      const Eigen::Vector2i c = h.WorldToCell(p);
      const Cell got = h.InBounds(c.x(), c.y()) ? imported.at(c.x(), c.y()) : Cell::kUnknown;
      ASSERT_EQ(got, original.at(i)) << "cell " << i << " at " << p.transpose();
    }
  }

  static std::string ErrorOf(const std::string& path, const OctomapSlice& slice = {}) {
    try {
      ImportOctomap(path, slice);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(OctomapIoTest, RoundTripPreservesEveryCell) {
  Rng rng(17);
  const OccupancyGrid grid = RandomGrid(40, 30, 0.1, {-2.0, 1.0}, rng);
  const std::string path = Path("belief.bt");
  ExportOctomap(grid, path);
  const OccupancyGrid back = ImportOctomap(path);
  EXPECT_DOUBLE_EQ(back.resolution(), 0.1);
  ExpectSameCells(grid, back);
  EXPECT_EQ(back.known_count(), grid.known_count());
}

TEST_F(OctomapIoTest, RoundTripWithUnalignedOriginAndSparseKnowledge) {
  Rng rng(23);
  OccupancyGrid grid = RandomGrid(25, 33, 0.25, {0.1, -0.3}, rng);
  // Leave a wide unknown border so the octree's bounding box is smaller.
  for (int iy = 0; iy < grid.height(); ++iy)
    for (int ix = 0; ix < grid.width(); ++ix)
      if (ix < 3 || iy > 28) grid.Set(grid.geometry().Index(ix, iy), Cell::kUnknown);
  const std::string path = Path("sparse.bt");
  ExportOctomap(grid, path, -0.5, 0.5);
  const OccupancyGrid back = ImportOctomap(path, {-0.2, 0.2, 0.0});
  EXPECT_LT(back.size(), grid.size());
  ExpectSameCells(grid, back);
}

TEST_F(OctomapIoTest, PrunedLeavesCoverEveryCell) {
  GridGeometry g;
  g.width = g.height = 16;
  g.resolution = 0.1;
  OccupancyGrid grid(g, Cell::kFree);  // uniform: the octree prunes to a few big leaves
  grid.Set(g.Index(5, 9), Cell::kOccupied);
  const std::string path = Path("pruned.bt");
  ExportOctomap(grid, path, 0.0, 1.6);
  const OccupancyGrid back = ImportOctomap(path);
  ASSERT_EQ(back.width(), 16);
  ASSERT_EQ(back.height(), 16);
  ExpectSameCells(grid, back);
}

TEST_F(OctomapIoTest, CoarserSliceIsOccupiedIfAnyVoxelIs) {
  Rng rng(2);
  const OccupancyGrid grid = RandomGrid(20, 20, 0.1, {0.0, 0.0}, rng);
  const std::string path = Path("coarse.bt");
  ExportOctomap(grid, path);
  const OccupancyGrid back = ImportOctomap(path, {0.1, 1.0, 0.2});
  ASSERT_EQ(back.width(), 10);
  ASSERT_EQ(back.height(), 10);
  for (int iy = 0; iy < 10; ++iy) {
    for (int ix = 0; ix < 10; ++ix) {
      uint8_t expected = 0;
      for (int k = 0; k < 4; ++k)
        expected = std::max(expected, static_cast<uint8_t>(grid.at(2 * ix + k % 2, 2 * iy + k / 2)));
      ASSERT_EQ(static_cast<uint8_t>(back.at(ix, iy)), expected) << ix << "," << iy;
    }
  }
}

TEST_F(OctomapIoTest, ReadsOtAndSlicesTheBand) {
  octomap::OcTree tree(0.1);
  // A column at (0.55, 0.55): free at z 0.35, occupied at z 2.05; a free voxel at (1.05, 0.55, 0.35).
  tree.updateNode(octomap::point3d(0.55f, 0.55f, 0.35f), false);
  tree.updateNode(octomap::point3d(0.55f, 0.55f, 2.05f), true);
  tree.updateNode(octomap::point3d(1.05f, 0.55f, 0.35f), false);
  const std::string path = Path("tree.ot");
  ASSERT_TRUE(tree.write(path));

  const OccupancyGrid low = ImportOctomap(path, {0.1, 1.0, 0.0});
  ASSERT_DOUBLE_EQ(low.resolution(), 0.1);
  const GridGeometry& g = low.geometry();
  EXPECT_EQ(g.width, 6);  // x from 0.5 to 1.1 m
  EXPECT_EQ(g.height, 1);
  auto at = [&](const OccupancyGrid& m, double x, double y) {
    const Eigen::Vector2i c = m.geometry().WorldToCell({x, y});
    return m.at(c.x(), c.y());
  };
  EXPECT_EQ(at(low, 0.55, 0.55), Cell::kFree);
  EXPECT_EQ(at(low, 1.05, 0.55), Cell::kFree);
  EXPECT_EQ(at(low, 0.75, 0.55), Cell::kUnknown);
  const OccupancyGrid high = ImportOctomap(path, {1.5, 2.5, 0.0});
  EXPECT_EQ(at(high, 0.55, 0.55), Cell::kOccupied);
  EXPECT_EQ(at(high, 1.05, 0.55), Cell::kUnknown);
  const OccupancyGrid all = ImportOctomap(path, {0.0, 3.0, 0.0});
  EXPECT_EQ(at(all, 0.55, 0.55), Cell::kOccupied);  // occupied wins over free
}

TEST_F(OctomapIoTest, EmptyBandThrowsNamingFile) {
  Rng rng(3);
  const std::string path = Path("band.bt");
  ExportOctomap(RandomGrid(5, 5, 0.1, {0.0, 0.0}, rng), path, 0.0, 0.5);
  const std::string err = ErrorOf(path, {2.0, 3.0, 0.0});
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_NE(err.find("z band"), std::string::npos) << err;
}

TEST_F(OctomapIoTest, MissingFileThrows) {
  const std::string path = Path("nope.bt");
  EXPECT_THROW(ImportOctomap(path), std::runtime_error);
  const std::string err = ErrorOf(path);
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
}

TEST_F(OctomapIoTest, CorruptFilesThrow) {
  Rng rng(99);
  const std::string noise = Path("noise.bt");
  {
    std::ofstream out(noise, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>(rng.UniformInt(256)));
  }
  EXPECT_THROW(ImportOctomap(noise), std::runtime_error);
  EXPECT_NE(ErrorOf(noise).find(noise), std::string::npos);

  const std::string empty = Path("empty.ot");
  std::ofstream(empty).close();
  EXPECT_THROW(ImportOctomap(empty), std::runtime_error);

  // A valid header with a truncated or garbage body.
  const std::string good = Path("good.bt");
  ExportOctomap(RandomGrid(30, 30, 0.1, {0.0, 0.0}, rng), good);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t data = bytes.find("data\n") + 5;
  ASSERT_LT(data, bytes.size());
  const std::string cut = Path("cut.bt");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, data + (bytes.size() - data) / 2);
  EXPECT_NE(ErrorOf(cut).find("corrupt"), std::string::npos) << ErrorOf(cut);
  const std::string garbage = Path("garbage.bt");
  {
    std::ofstream out(garbage, std::ios::binary);
    out << bytes.substr(0, data);
    for (int i = 0; i < 64; ++i) out.put(static_cast<char>(0xFF));  // "inner node" everywhere, too deep
  }
  EXPECT_NE(ErrorOf(garbage).find("corrupt"), std::string::npos) << ErrorOf(garbage);
}

TEST_F(OctomapIoTest, NonOcTreeThrows) {
  octomap::ColorOcTree tree(0.1);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.5f), true);
  const std::string path = Path("color.ot");
  ASSERT_TRUE(tree.write(path));
  const std::string err = ErrorOf(path);
  EXPECT_NE(err.find("not an OcTree"), std::string::npos) << err;
  EXPECT_NE(err.find(path), std::string::npos) << err;
}

TEST_F(OctomapIoTest, ExportRejectsBadBandAndUnwritablePath) {
  Rng rng(4);
  const OccupancyGrid grid = RandomGrid(4, 4, 0.1, {0.0, 0.0}, rng);
  EXPECT_THROW(ExportOctomap(grid, Path("x.bt"), 0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(ExportOctomap(grid, Path("no/such/dir/x.bt")), std::runtime_error);
}

}  // namespace
}  // namespace dexplore
