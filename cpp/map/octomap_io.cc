#include "dexplore/map/octomap_io.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dexplore {

namespace {

constexpr const char* kBinaryHeader = "# Octomap OcTree binary file";
constexpr const char* kFullHeader = "# Octomap OcTree file";
constexpr int kTreeDepth = 16;                  // OctoMap's fixed maximum depth
constexpr int64_t kMaxSliceCells = int64_t{1} << 28;

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw std::runtime_error("ImportOctomap: '" + path + "' " + problem);
}

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

struct Header {
  bool binary = false;
  std::string id;
  double resolution = 0.0;
  int64_t size = -1;
};

// Parses the text header up to and including the "data" line; the stream is
// left at the first byte of the node data.
Header ReadHeader(std::istream& in, const std::string& path) {
  Header h;
  std::string line;
  if (!std::getline(in, line)) Fail(path, "is empty; expected an OctoMap .bt or .ot file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (StartsWith(line, kBinaryHeader)) {
    h.binary = true;
  } else if (StartsWith(line, kFullHeader)) {
    h.binary = false;
  } else {
    Fail(path, "is not an OctoMap file (no '# Octomap OcTree' header line); is it corrupt?");
  }
  for (int lines = 0; lines < 1000 && std::getline(in, line); ++lines) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "data") {
      if (h.id.empty()) Fail(path, "has a corrupt header: no 'id' line before 'data'");
      if (!(h.resolution > 0.0) || !std::isfinite(h.resolution))
        Fail(path, "has a corrupt header: missing or non-positive 'res'");
      if (h.size < 0) Fail(path, "has a corrupt header: missing or negative 'size'");
      return h;
    }
    if (key == "id") {
      fields >> h.id;
    } else if (key == "res") {
      if (!(fields >> h.resolution)) Fail(path, "has a corrupt header: unreadable 'res'");
    } else if (key == "size") {
      if (!(fields >> h.size)) Fail(path, "has a corrupt header: unreadable 'size'");
    } else {
      Fail(path, "has a corrupt header: unexpected line '" + line.substr(0, 40) + "'");
    }
  }
  Fail(path, "has a corrupt header: no 'data' line");
}

// OctoMap's readers trust the node stream (no depth limit, no end-of-stream
// check), so a damaged body would recurse without bound. Walk it first.
// Binary node: 2 bytes, 2 bits per child (01 occupied leaf, 10 free leaf,
// 11 inner). Full (.ot) OcTree node: float log-odds, 1 byte child mask.
bool ValidBinaryNode(std::istream& in, int depth, int64_t* nodes) {
  unsigned char bits[2];
  if (!in.read(reinterpret_cast<char*>(bits), 2)) return false;
  ++*nodes;
  for (int half = 0; half < 2; ++half) {
    for (int i = 0; i < 4; ++i) {
      const int code = (bits[half] >> (2 * i)) & 3;
      if (code != 3) continue;
      if (depth + 1 >= kTreeDepth) return false;  // a node at full depth cannot have children
      if (!ValidBinaryNode(in, depth + 1, nodes)) return false;
    }
  }
  return true;
}

bool ValidFullNode(std::istream& in, int depth, int64_t* nodes) {
  char value[sizeof(float)];
  unsigned char mask = 0;
  if (!in.read(value, sizeof(float))) return false;
  if (!in.read(reinterpret_cast<char*>(&mask), 1)) return false;
  ++*nodes;
  if (mask != 0 && depth >= kTreeDepth) return false;
  for (int i = 0; i < 8; ++i)
    if (((mask >> i) & 1) && !ValidFullNode(in, depth + 1, nodes)) return false;
  return true;
}

/// Debian's liboctomap is built with its debug prints on: every read writes
/// "Reading binary octree type OcTree" and " done." to stderr. The file is
/// validated before OctoMap reads it, so what it would say is noise; stderr is
/// pointed at /dev/null for the read and restored whatever happens.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

std::unique_ptr<octomap::OcTree> ReadTree(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot be opened (missing or unreadable); check the path");
  const Header header = ReadHeader(in, path);
  if (header.id != "OcTree")
    Fail(path, "holds an octree of type '" + header.id + "', not an OcTree; convert it to an OcTree first");
  if (header.size > 0) {
    int64_t nodes = 0;
    const bool ok = header.binary ? ValidBinaryNode(in, 0, &nodes) : ValidFullNode(in, 0, &nodes);
    if (!ok) Fail(path, "is corrupt: the node data is truncated or malformed");
  }
  in.clear();
  in.seekg(0);
  std::unique_ptr<octomap::OcTree> tree;
  if (header.binary) {
    tree = std::make_unique<octomap::OcTree>(header.resolution);
    bool read = false;
    {
      const QuietStderr quiet;
      read = tree->readBinary(in);
    }
    if (!read) Fail(path, "is corrupt: OctoMap could not read the binary data");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> any;
    {
      const QuietStderr quiet;
      any.reset(octomap::AbstractOcTree::read(in));
    }
    if (!any) Fail(path, "is corrupt: OctoMap could not read the .ot data");
    auto* as_octree = dynamic_cast<octomap::OcTree*>(any.get());
    if (as_octree == nullptr)
      Fail(path, "holds a " + any->getTreeType() + ", not an OcTree; convert it to an OcTree first");
    any.release();
    tree.reset(as_octree);
  }
  return tree;
}

}  // namespace

void ExportOctomap(const OccupancyGrid& grid, const std::string& path, double z_min, double z_max) {
  if (!(z_max > z_min) || !std::isfinite(z_min) || !std::isfinite(z_max))
    throw std::invalid_argument("ExportOctomap: need z_min < z_max (metres), got [" + std::to_string(z_min) + ", " +
                                std::to_string(z_max) + "]");
  const GridGeometry& g = grid.geometry();
  const double res = g.resolution;
  if (grid.size() == 0) throw std::invalid_argument("ExportOctomap: the grid is empty");
  // Voxel layers whose centre lies in the band; at least one.
  const double eps = 1e-9;
  const int64_t k0 = static_cast<int64_t>(std::ceil(z_min / res - 0.5 - eps));
  int64_t k1 = static_cast<int64_t>(std::floor(z_max / res - 0.5 + eps));
  if (k1 < k0) k1 = k0;
  octomap::OcTree tree(res);
  const float occ = tree.getClampingThresMaxLog(), free = tree.getClampingThresMinLog();
  const double x_lo = g.origin.x(), y_lo = g.origin.y();
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const Cell c = grid.at(ix, iy);
      if (c == Cell::kUnknown) continue;
      const double x = x_lo + (ix + 0.5) * res, y = y_lo + (iy + 0.5) * res;
      for (int64_t k = k0; k <= k1; ++k) {
        octomap::OcTreeKey key;
        if (!tree.coordToKeyChecked(x, y, (static_cast<double>(k) + 0.5) * res, key))
          throw std::runtime_error("ExportOctomap: the grid or z band exceeds OctoMap's extent at " +
                                   std::to_string(res) + " m resolution (" + path + ")");
        tree.setNodeValue(key, c == Cell::kOccupied ? occ : free, true);
      }
    }
  }
  tree.updateInnerOccupancy();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("ExportOctomap: cannot open '" + path + "' for writing; check the directory");
  bool written = false;
  {
    const QuietStderr quiet;  // OctoMap's own progress prints
    written = tree.writeBinary(out) && out.flush();
  }
  if (!written)
    throw std::runtime_error("ExportOctomap: writing '" + path + "' failed (disk full or I/O error)");
}

OccupancyGrid ImportOctomap(const std::string& path, const OctomapSlice& slice) {
  if (!(slice.z_max > slice.z_min))
    throw std::invalid_argument("ImportOctomap: need slice.z_min < slice.z_max (metres)");
  std::unique_ptr<octomap::OcTree> tree = ReadTree(path);
  const double tres = tree->getResolution();
  const double res = slice.resolution > 0.0 ? slice.resolution : tres;
  if (tree->size() == 0) Fail(path, "is an empty OcTree (no voxels)");

  // x-y bounding box of the whole map, in voxel units of the tree (exact integers).
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, y0 = inf, x1 = -inf, y1 = -inf;
  const double ztol = 1e-3 * tres;
  bool any_in_band = false;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const double half = it.getSize() / 2.0;
    x0 = std::min(x0, it.getX() - half);
    y0 = std::min(y0, it.getY() - half);
    x1 = std::max(x1, it.getX() + half);
    y1 = std::max(y1, it.getY() + half);
    const double z = it.getZ();
    if (z - half < slice.z_max - ztol && z + half > slice.z_min + ztol) any_in_band = true;
  }
  if (!any_in_band)
    Fail(path, "has no voxel in the z band [" + std::to_string(slice.z_min) + ", " + std::to_string(slice.z_max) +
                   "] m; choose a band that intersects the map");
  x0 = std::round(x0 / tres) * tres;
  y0 = std::round(y0 / tres) * tres;
  x1 = std::round(x1 / tres) * tres;
  y1 = std::round(y1 / tres) * tres;

  const double eps = 1e-6;
  GridGeometry g;
  g.resolution = res;
  g.origin = {x0, y0};
  const int64_t w = std::max<int64_t>(1, static_cast<int64_t>(std::ceil((x1 - x0) / res - eps)));
  const int64_t h = std::max<int64_t>(1, static_cast<int64_t>(std::ceil((y1 - y0) / res - eps)));
  if (w * h > kMaxSliceCells)
    Fail(path, "would slice into " + std::to_string(w) + "x" + std::to_string(h) +
                   " cells; pass a coarser slice.resolution");
  g.width = static_cast<int>(w);
  g.height = static_cast<int>(h);
  OccupancyGrid grid(g);

  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const double half = it.getSize() / 2.0;
    const double z = it.getZ();
    if (!(z - half < slice.z_max - ztol && z + half > slice.z_min + ztol)) continue;
    const Cell value = tree->isNodeOccupied(*it) ? Cell::kOccupied : Cell::kFree;
    const double lx = (it.getX() - half - x0) / res, hx = (it.getX() + half - x0) / res;
    const double ly = (it.getY() - half - y0) / res, hy = (it.getY() + half - y0) / res;
    const int ix0 = std::max(0, static_cast<int>(std::floor(lx + eps)));
    const int ix1 = std::min(g.width, static_cast<int>(std::ceil(hx - eps)));
    const int iy0 = std::max(0, static_cast<int>(std::floor(ly + eps)));
    const int iy1 = std::min(g.height, static_cast<int>(std::ceil(hy - eps)));
    for (int iy = iy0; iy < iy1; ++iy)
      for (int ix = ix0; ix < ix1; ++ix) grid.Observe(g.Index(ix, iy), value);
  }
  return grid;
}

}  // namespace dexplore
