#include "dexplore/world/world_generators.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "dexplore/common/rng.h"

namespace dexplore {
namespace {

using Eigen::Vector2d;

constexpr uint8_t kFreeV = static_cast<uint8_t>(Cell::kFree);
constexpr uint8_t kOccV = static_cast<uint8_t>(Cell::kOccupied);
constexpr double kStartAreaM = 5.0;   // side of the square kept free around default_start
constexpr double kBorderWallM = 0.5;  // border wall thickness (at least one cell)
constexpr double kMinResolutionM = 0.05;
constexpr double kMaxResolutionM = 1.0;

const std::vector<std::string>& Kinds() {
  static const std::vector<std::string> kinds{"open", "forest", "urban", "tunnel"};
  return kinds;
}

std::string KindList() {
  std::string out;
  for (const auto& k : Kinds()) out += (out.empty() ? "" : ", ") + k;
  return out;
}

uint64_t KindIndex(const std::string& kind) {
  const auto& kinds = Kinds();
  const auto it = std::find(kinds.begin(), kinds.end(), kind);
  if (it == kinds.end())
    throw std::invalid_argument("unknown world kind '" + kind + "'; use one of: " + KindList());
  return static_cast<uint64_t>(it - kinds.begin());
}

struct Rect {
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  bool Intersects(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// A metric raster: shapes are tested against cell centres, so the same
// shapes give the same world at any resolution (up to rasterisation).
class Canvas {
 public:
  Canvas(double width_m, double height_m, double resolution, uint8_t fill)
      : res_(resolution),
        width_(std::max(8, static_cast<int>(std::lround(width_m / resolution)))),
        height_(std::max(8, static_cast<int>(std::lround(height_m / resolution)))),
        cells_(static_cast<size_t>(width_) * static_cast<size_t>(height_), fill),
        occupied_(fill == kOccV ? static_cast<int64_t>(cells_.size()) : 0) {}

  int width() const { return width_; }
  int height() const { return height_; }
  double res() const { return res_; }
  double width_m() const { return width_ * res_; }
  double height_m() const { return height_ * res_; }
  const std::vector<uint8_t>& cells() const { return cells_; }
  double OccupiedFraction() const { return static_cast<double>(occupied_) / static_cast<double>(cells_.size()); }

  int IndexOf(const Vector2d& p) const {
    const int ix = static_cast<int>(std::floor(p.x() / res_));
    const int iy = static_cast<int>(std::floor(p.y() / res_));
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return -1;
    return iy * width_ + ix;
  }
  bool FreeAt(const Vector2d& p) const {
    const int i = IndexOf(p);
    return i >= 0 && cells_[i] == kFreeV;
  }
  void SetCell(int i, uint8_t v) {
    occupied_ += static_cast<int64_t>(v == kOccV) - static_cast<int64_t>(cells_[i] == kOccV);
    cells_[i] = v;
  }

  // Cells whose centre c lies in the half-open box [x0, x1) x [y0, y1) and
  // satisfies inside(c) are set to v.
  template <class Inside>
  void FillWhere(const Rect& box, uint8_t v, Inside inside) {
    const int ix0 = std::max(0, static_cast<int>(std::ceil(box.x0 / res_ - 0.5)));
    const int ix1 = std::min(width_, static_cast<int>(std::ceil(box.x1 / res_ - 0.5)));
    const int iy0 = std::max(0, static_cast<int>(std::ceil(box.y0 / res_ - 0.5)));
    const int iy1 = std::min(height_, static_cast<int>(std::ceil(box.y1 / res_ - 0.5)));
    for (int iy = iy0; iy < iy1; ++iy)
      for (int ix = ix0; ix < ix1; ++ix)
        if (inside(Vector2d((ix + 0.5) * res_, (iy + 0.5) * res_))) SetCell(iy * width_ + ix, v);
  }
  void FillRect(const Rect& r, uint8_t v) {
    FillWhere(r, v, [](const Vector2d&) { return true; });
  }
  void FillDisc(const Vector2d& c, double r, uint8_t v) {
    const double r2 = r * r;
    FillWhere({c.x() - r, c.y() - r, c.x() + r + res_, c.y() + r + res_}, v,
              [&](const Vector2d& p) { return (p - c).squaredNorm() <= r2; });
  }
  // All points within r of the segment ab.
  void FillCapsule(const Vector2d& a, const Vector2d& b, double r, uint8_t v) {
    const Vector2d ab = b - a;
    const double len2 = std::max(ab.squaredNorm(), 1e-12);
    const double r2 = r * r;
    FillWhere({std::min(a.x(), b.x()) - r, std::min(a.y(), b.y()) - r, std::max(a.x(), b.x()) + r + res_,
               std::max(a.y(), b.y()) + r + res_},
              v, [&](const Vector2d& p) {
                const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
                return (p - (a + t * ab)).squaredNorm() <= r2;
              });
  }
  void DrawBorder() {
    const double w = width_m(), h = height_m();
    FillRect({0, 0, w, kBorderWallM}, kOccV);
    FillRect({0, h - kBorderWallM, w, h}, kOccV);
    FillRect({0, 0, kBorderWallM, h}, kOccV);
    FillRect({w - kBorderWallM, 0, w, h}, kOccV);
    for (int ix = 0; ix < width_; ++ix) {
      SetCell(ix, kOccV);
      SetCell((height_ - 1) * width_ + ix, kOccV);
    }
    for (int iy = 0; iy < height_; ++iy) {
      SetCell(iy * width_, kOccV);
      SetCell(iy * width_ + width_ - 1, kOccV);
    }
  }

  // Marks free cells reachable from `start` (8-connected, a diagonal step
  // needs both orthogonal neighbours free, as robots move). Returns the count.
  int64_t Reach(int start, std::vector<uint8_t>& mark) const {
    mark.assign(cells_.size(), 0);
    if (start < 0 || cells_[start] != kFreeV) return 0;
    std::vector<int> queue{start};
    mark[start] = 1;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int i = queue[head];
      const int ix = i % width_, iy = i / width_;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int x = ix + dx, y = iy + dy;
          if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
          const int j = y * width_ + x;
          if (mark[j] || cells_[j] != kFreeV) continue;
          if (dx != 0 && dy != 0 && (cells_[iy * width_ + x] != kFreeV || cells_[y * width_ + ix] != kFreeV)) continue;
          mark[j] = 1;
          queue.push_back(j);
        }
      }
    }
    return static_cast<int64_t>(queue.size());
  }

  // Occupied fraction once unreachable free pockets are filled.
  double ReachableOccupiedFraction(const Vector2d& start, std::vector<uint8_t>& mark) const {
    const int64_t free = Reach(IndexOf(start), mark);
    return 1.0 - static_cast<double>(free) / static_cast<double>(cells_.size());
  }

 private:
  double res_;
  int width_, height_;
  std::vector<uint8_t> cells_;
  int64_t occupied_;
};

// Occupied components smaller than max_area_m2 that do not touch the border
// become free (rock specks left where tunnels cross at sharp angles).
void RemoveSmallIslands(Canvas& cv, double max_area_m2) {
  const int w = cv.width(), h = cv.height();
  const int64_t max_cells = static_cast<int64_t>(max_area_m2 / (cv.res() * cv.res()));
  const auto& cells = cv.cells();
  std::vector<uint8_t> seen(cells.size(), 0);
  std::vector<int> comp;
  for (int s = 0; s < w * h; ++s) {
    if (seen[s] || cells[s] != kOccV) continue;
    comp.assign(1, s);
    seen[s] = 1;
    bool touches_border = false;
    for (size_t head = 0; head < comp.size(); ++head) {
      const int i = comp[head], ix = i % w, iy = i / w;
      if (ix == 0 || iy == 0 || ix == w - 1 || iy == h - 1) touches_border = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = ix + dx, y = iy + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          const int j = y * w + x;
          if (!seen[j] && cells[j] == kOccV) {
            seen[j] = 1;
            comp.push_back(j);
          }
        }
    }
    if (!touches_border && static_cast<int64_t>(comp.size()) <= max_cells)
      for (int i : comp) cv.SetCell(i, kFreeV);
  }
}

// Start square free, border occupied, unreachable free pockets filled.
void Finalize(Canvas& cv, const Vector2d& start) {
  const double h = 0.5 * kStartAreaM;
  cv.FillRect({start.x() - h, start.y() - h, start.x() + h, start.y() + h}, kFreeV);
  cv.DrawBorder();
  std::vector<uint8_t> mark;
  cv.Reach(cv.IndexOf(start), mark);
  const auto& cells = cv.cells();
  for (size_t i = 0; i < cells.size(); ++i)
    if (cells[i] == kFreeV && !mark[i]) cv.SetCell(static_cast<int>(i), kOccV);
}

// ---------------------------------------------------------------- forest

struct Blob {
  Vector2d c;
  double r;  // bounding radius, metres
};

void GenerateForest(Canvas& cv, Rng& rng, const Vector2d& start) {
  constexpr double kTarget = 0.20;
  constexpr double kThicketShare = 0.7;  // of the occupied area above the border
  constexpr double kGapThicket = 1.6;     // clear gap to a thicket, metres
  constexpr double kGapTrunk = 1.1;       // clear gap between trunks, metres
  constexpr double kClearStart = 5.0;     // no obstacle within this radius of the start
  constexpr int kMaxFails = 4000;
  const double w = cv.width_m(), h = cv.height_m();
  cv.DrawBorder();
  const double border = cv.OccupiedFraction();
  // One stream per phase, so a phase that stops one obstacle earlier (at
  // another resolution) does not shift the draws of the next.
  Rng field_rng(rng.NextU64()), thicket_rng(rng.NextU64()), trunk_rng(rng.NextU64());

  // A smooth density field gives clearings and denser stands.
  struct Bump {
    Vector2d c;
    double inv_2s2, a;
  };
  std::vector<Bump> bumps;
  for (int i = 0; i < 7; ++i) {
    const Vector2d c(field_rng.Uniform(0, w), field_rng.Uniform(0, h));
    const double s = field_rng.Uniform(6.0, 12.0);
    bumps.push_back({c, 1.0 / (2 * s * s), field_rng.Uniform(-0.6, 0.6)});
  }
  auto density = [&](const Vector2d& p) {
    double d = 0.6;
    for (const Bump& b : bumps) d += b.a * std::exp(-(p - b.c).squaredNorm() * b.inv_2s2);
    return std::clamp(d, 0.15, 1.0);
  };

  std::vector<Blob> blobs;
  auto fits = [&](const Vector2d& c, double r, double gap) {
    const double m = kBorderWallM + kGapTrunk + r;
    if (c.x() < m || c.y() < m || c.x() > w - m || c.y() > h - m) return false;
    if ((c - start).norm() < kClearStart + r) return false;
    for (const Blob& b : blobs) {
      const double g = b.r > 1.0 ? std::max(gap, kGapThicket) : gap;
      if ((c - b.c).squaredNorm() < (r + b.r + g) * (r + b.r + g)) return false;
    }
    return true;
  };

  const double thicket_target = border + kThicketShare * (kTarget - border);
  for (int fails = 0; cv.OccupiedFraction() < thicket_target && fails < kMaxFails;) {
    const double r = thicket_rng.Uniform(2.0, 4.5);
    const Vector2d c(thicket_rng.Uniform(0, w), thicket_rng.Uniform(0, h));
    if (thicket_rng.Uniform() > density(c) || !fits(c, r, kGapThicket)) {
      ++fails;
      continue;
    }
    fails = 0;
    blobs.push_back({c, r});
    cv.FillDisc(c, std::min(1.2, 0.6 * r), kOccV);
    const int n = static_cast<int>(r * r) + static_cast<int>(thicket_rng.UniformInt(6));
    for (int k = 0; k < n; ++k) {
      const double rr = thicket_rng.Uniform(0.45, 1.1);
      const double ang = thicket_rng.Uniform(0, 2 * M_PI);
      const double rad = (r - rr) * std::sqrt(thicket_rng.Uniform());
      cv.FillDisc(c + rad * Vector2d(std::cos(ang), std::sin(ang)), rr, kOccV);
    }
  }
  for (int fails = 0; cv.OccupiedFraction() < kTarget && fails < kMaxFails;) {
    const double r = trunk_rng.Uniform(0.3, 1.0);
    const Vector2d c(trunk_rng.Uniform(0, w), trunk_rng.Uniform(0, h));
    if (trunk_rng.Uniform() > density(c) || !fits(c, r, kGapTrunk)) {
      ++fails;
      continue;
    }
    fails = 0;
    blobs.push_back({c, r});
    cv.FillDisc(c, r, kOccV);
  }
}

// ---------------------------------------------------------------- urban

constexpr double kWallM = 0.5;  // building walls, metres (>= the coarsest sensible cell)

// A rectangle seen along its long axis u and across it, v.
struct Frame {
  bool u_is_x;
  Rect ToWorld(double u0, double u1, double v0, double v1) const {
    return u_is_x ? Rect{u0, v0, u1, v1} : Rect{v0, u0, v1, u1};
  }
  Vector2d Point(double u, double v) const { return u_is_x ? Vector2d(u, v) : Vector2d(v, u); }
};

void SplitBlocks(const Rect& r, Rng& rng, std::vector<Rect>& blocks, std::vector<Rect>& streets) {
  constexpr double kMaxBlock = 32.0, kMinBlock = 11.0;
  const bool split_x = r.w() >= r.h();
  const double len = split_x ? r.w() : r.h();
  const double lo = split_x ? r.x0 : r.y0;
  const double roll = rng.Uniform();
  const bool split = len > kMaxBlock || (len > 2 * kMinBlock + 8 && roll < 0.2);
  if (!split) {
    blocks.push_back(r);
    return;
  }
  const double sw = rng.Uniform(3.0, 6.0);
  double pos = lo + len * rng.Uniform(0.35, 0.65);
  pos = std::clamp(pos, lo + kMinBlock + 0.5 * sw, lo + len - kMinBlock - 0.5 * sw);
  const double a = pos - 0.5 * sw, b = pos + 0.5 * sw;
  if (split_x) {
    streets.push_back({a, r.y0, b, r.y1});
    SplitBlocks({r.x0, r.y0, a, r.y1}, rng, blocks, streets);
    SplitBlocks({b, r.y0, r.x1, r.y1}, rng, blocks, streets);
  } else {
    streets.push_back({r.x0, a, r.x1, b});
    SplitBlocks({r.x0, r.y0, r.x1, a}, rng, blocks, streets);
    SplitBlocks({r.x0, b, r.x1, r.y1}, rng, blocks, streets);
  }
}

void SplitLots(const Rect& r, Rng& rng, std::vector<Rect>& lots) {
  constexpr double kMaxLot = 16.0, kMinLot = 6.0;
  const bool split_x = r.w() >= r.h();
  const double len = split_x ? r.w() : r.h();
  const double lo = split_x ? r.x0 : r.y0;
  const double roll = rng.Uniform();
  if (len < 2 * kMinLot || (len <= kMaxLot && roll >= 0.25)) {
    lots.push_back(r);
    return;
  }
  const double gap = rng.Uniform() < 0.35 ? rng.Uniform(1.5, 2.5) : 0.0;
  double pos = lo + len * rng.Uniform(0.35, 0.65);
  pos = std::clamp(pos, lo + kMinLot + 0.5 * gap, lo + len - kMinLot - 0.5 * gap);
  const double a = pos - 0.5 * gap, b = pos + 0.5 * gap;
  if (split_x) {
    SplitLots({r.x0, r.y0, a, r.y1}, rng, lots);
    SplitLots({b, r.y0, r.x1, r.y1}, rng, lots);
  } else {
    SplitLots({r.x0, r.y0, r.x1, a}, rng, lots);
    SplitLots({r.x0, b, r.x1, r.y1}, rng, lots);
  }
}

// Turns a solid building into rooms along a corridor with doorways. Returns
// false (leaving a partial carving the caller undoes) if no exterior door
// could open onto free space.
bool CarveBuilding(Canvas& cv, const Rect& b, Rng& rng) {
  constexpr double t = kWallM;
  constexpr double kMinRoom = 2.5;
  const Frame f{b.w() >= b.h()};
  const double u0 = f.u_is_x ? b.x0 : b.y0, u1 = f.u_is_x ? b.x1 : b.y1;
  const double v0 = f.u_is_x ? b.y0 : b.x0, v1 = f.u_is_x ? b.y1 : b.x1;
  const double inner_w = (v1 - v0) - 2 * t, inner_l = (u1 - u0) - 2 * t;
  if (inner_w < kMinRoom || inner_l < kMinRoom) return false;

  struct Door {
    Rect cut;                  // wall cells to clear
    Vector2d face_a, face_b;   // points on the outer face spanning the door
    Vector2d out;              // outward unit normal
  };
  auto opens = [&](const Door& d) {
    for (double s : {0.3, 1.0})
      if (!cv.FreeAt(d.face_a + s * d.out) || !cv.FreeAt(d.face_b + s * d.out)) return false;
    return true;
  };
  // A door in the outer wall at side v0 (side < 0) or v1, spanning u in [a, a + dw].
  auto long_side_door = [&](double a, double dw, int side) {
    const double vf = side < 0 ? v0 : v1;
    const double vin = side < 0 ? v0 : v1 - t;
    const Vector2d out = f.Point(0, side < 0 ? -1.0 : 1.0);
    return Door{f.ToWorld(a, a + dw, vin, vin + t), f.Point(a + 0.25, vf), f.Point(a + dw - 0.25, vf), out};
  };
  auto end_door = [&](double a, double dw, int side) {
    const double uf = side < 0 ? u0 : u1;
    const double uin = side < 0 ? u0 : u1 - t;
    const Vector2d out = f.Point(side < 0 ? -1.0 : 1.0, 0);
    return Door{f.ToWorld(uin, uin + t, a, a + dw), f.Point(uf, a + 0.25), f.Point(uf, a + dw - 0.25), out};
  };

  cv.FillRect(f.ToWorld(u0 + t, u1 - t, v0 + t, v1 - t), kFreeV);
  const double cw = rng.Uniform(1.5, 2.2);
  std::vector<Door> preferred, optional;
  struct Strip {
    double v0, v1;
    int outer_side;     // which outer long wall the strip touches (-1 / +1)
    double door_v0;     // corridor wall the rooms open through
  };
  std::vector<Strip> strips;
  const double lo = v0 + t, hi = v1 - t;
  if (inner_w >= 2 * kMinRoom + cw + 2 * t) {
    const double d1 = (inner_w - cw - 2 * t) * rng.Uniform(0.4, 0.6);
    const double c0 = lo + d1 + t, c1 = c0 + cw;
    cv.FillRect(f.ToWorld(u0 + t, u1 - t, c0 - t, c0), kOccV);
    cv.FillRect(f.ToWorld(u0 + t, u1 - t, c1, c1 + t), kOccV);
    strips.push_back({lo, c0 - t, -1, c0 - t});
    strips.push_back({c1 + t, hi, +1, c1});
    preferred.push_back(end_door(c0, cw, -1));
    preferred.push_back(end_door(c0, cw, +1));
  } else if (inner_w >= kMinRoom + cw + t) {
    const bool corridor_low = rng.Uniform() < 0.5;
    const double c0 = corridor_low ? lo : hi - cw, c1 = c0 + cw;
    if (corridor_low) {
      cv.FillRect(f.ToWorld(u0 + t, u1 - t, c1, c1 + t), kOccV);
      strips.push_back({c1 + t, hi, +1, c1});
      optional.push_back(long_side_door(u0 + t + rng.Uniform(0, std::max(0.0, inner_l - 1.4)), 1.2, -1));
    } else {
      cv.FillRect(f.ToWorld(u0 + t, u1 - t, c0 - t, c0), kOccV);
      strips.push_back({lo, c0 - t, -1, c0 - t});
      optional.push_back(long_side_door(u0 + t + rng.Uniform(0, std::max(0.0, inner_l - 1.4)), 1.2, +1));
    }
    preferred.push_back(end_door(c0, cw, -1));
    preferred.push_back(end_door(c0, cw, +1));
  } else {
    for (int side : {-1, 1}) {
      const double dw = rng.Uniform(1.0, 1.4);
      optional.push_back(long_side_door(u0 + t + rng.Uniform(0, std::max(0.0, inner_l - dw)), dw, side));
      optional.push_back(end_door(lo + rng.Uniform(0, std::max(0.0, inner_w - dw)), dw, side));
    }
  }

  for (const Strip& s : strips) {
    double u = u0 + t;
    while (u < u1 - t - 1e-9) {
      double len = rng.Uniform(3.0, 5.0);
      if (u + len + t + kMinRoom > u1 - t) len = u1 - t - u;  // the last room takes the rest
      const double dw = rng.Uniform(1.0, 1.4);
      const double a = u + rng.Uniform(0, std::max(0.0, len - dw));
      cv.FillRect(f.ToWorld(a, a + std::min(dw, len), s.door_v0, s.door_v0 + t), kFreeV);
      if (rng.Uniform() < 0.2) optional.push_back(long_side_door(a, std::min(dw, len), s.outer_side));
      if (u + len < u1 - t - 1e-9) cv.FillRect(f.ToWorld(u + len, u + len + t, s.v0, s.v1), kOccV);
      u += len + t;
    }
  }

  int opened = 0;
  for (const Door& d : preferred)
    if (opens(d)) {
      cv.FillRect(d.cut, kFreeV);
      ++opened;
    }
  for (const Door& d : optional)
    if ((opened == 0 || rng.Uniform() < 0.5) && opens(d)) {
      cv.FillRect(d.cut, kFreeV);
      ++opened;
    }
  return opened > 0;
}

Vector2d GenerateUrban(Canvas& cv, Rng& rng) {
  constexpr double kTarget = 0.65;
  constexpr double kPlazaM = 7.0;
  const double w = cv.width_m(), h = cv.height_m();
  std::vector<Rect> blocks, streets;
  SplitBlocks({0, 0, w, h}, rng, blocks, streets);

  // Start on the street junction nearest the lower-left corner.
  Vector2d start(0.5 * w, 0.5 * h);
  double best = 1e300;
  for (const Rect& a : streets) {
    if (a.w() > a.h()) continue;  // a: runs along y
    for (const Rect& b : streets) {
      if (b.w() <= b.h()) continue;  // b: runs along x
      constexpr double e = 1e-6;
      if (!(b.x0 <= a.x1 + e && b.x1 >= a.x0 - e && a.y0 <= b.y1 + e && a.y1 >= b.y0 - e)) continue;
      const Vector2d j(0.5 * (a.x0 + a.x1), 0.5 * (b.y0 + b.y1));
      if (j.squaredNorm() < best) {
        best = j.squaredNorm();
        start = j;
      }
    }
  }
  const double hp = 0.5 * kPlazaM;
  const Rect plaza{start.x() - hp, start.y() - hp, start.x() + hp, start.y() + hp};

  cv.FillRect({0, 0, w, h}, kFreeV);
  std::vector<Rect> buildings;
  for (const Rect& blk : blocks) SplitLots(blk, rng, buildings);
  for (const Rect& b : buildings) cv.FillRect(b, kOccV);
  cv.DrawBorder();
  cv.FillRect(plaza, kFreeV);

  std::vector<size_t> order(buildings.size());
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.UniformInt(i)]);
  // Each building draws from its own stream: its layout does not depend on
  // which buildings were opened before it.
  const uint64_t building_seed = rng.NextU64();
  std::vector<uint8_t> mark;
  double occ = cv.ReachableOccupiedFraction(start, mark);
  for (size_t i : order) {
    if (occ <= kTarget) break;
    const Rect& b = buildings[i];
    if (b.Intersects(plaza)) continue;
    Rng building_rng = Rng::Derive(building_seed, i);
    const bool opened = CarveBuilding(cv, b, building_rng);
    const double after = opened ? cv.ReachableOccupiedFraction(start, mark) : occ;
    if (!opened || std::abs(after - kTarget) > std::abs(occ - kTarget)) {
      cv.FillRect(b, kOccV);
      cv.FillRect(plaza, kFreeV);
      continue;
    }
    occ = after;
  }
  return start;
}

// ---------------------------------------------------------------- tunnel

struct Edge {
  double weight;
  int a, b;
};

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

void CarveTunnel(Canvas& cv, Rng& rng, const Vector2d& a, const Vector2d& b) {
  const double r = 0.5 * rng.Uniform(3.5, 5.0);
  const Vector2d d = b - a;
  const Vector2d n(-d.y(), d.x());
  Vector2d prev = a;
  for (double s : {1.0 / 3.0, 2.0 / 3.0}) {
    const Vector2d p = a + s * d + rng.Uniform(-0.1, 0.1) * n;
    cv.FillCapsule(prev, p, r, kFreeV);
    prev = p;
  }
  cv.FillCapsule(prev, b, r, kFreeV);
}

void CarveCavern(Canvas& cv, Rng& rng, const Vector2d& c) {
  const int n = 4 + static_cast<int>(rng.UniformInt(4));
  cv.FillDisc(c, rng.Uniform(3.0, 4.5), kFreeV);
  for (int k = 0; k < n; ++k) {
    const double ang = rng.Uniform(0, 2 * M_PI);
    const double rad = rng.Uniform(1.0, 4.0);
    cv.FillDisc(c + rad * Vector2d(std::cos(ang), std::sin(ang)), rng.Uniform(2.0, 4.0), kFreeV);
  }
}

void GenerateTunnel(Canvas& cv, Rng& rng, const Vector2d& start, std::map<std::string, double>* stats) {
  constexpr double kTarget = 0.60;
  constexpr double kSpacing = 11.0;  // minimum distance between junctions, metres
  constexpr double kMargin = 5.0;
  const double w = cv.width_m(), h = cv.height_m();

  std::vector<Vector2d> nodes{start};
  for (int fails = 0; fails < 3000;) {
    const Vector2d p(rng.Uniform(kMargin, w - kMargin), rng.Uniform(kMargin, h - kMargin));
    bool ok = true;
    for (const Vector2d& q : nodes)
      if ((p - q).squaredNorm() < kSpacing * kSpacing) {
        ok = false;
        break;
      }
    if (!ok) {
      ++fails;
      continue;
    }
    fails = 0;
    nodes.push_back(p);
  }
  const int n = static_cast<int>(nodes.size());
  std::vector<Edge> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double d = (nodes[i] - nodes[j]).norm();
      if (d < 1.8 * kSpacing) edges.push_back({d * rng.Uniform(0.5, 1.5), i, j});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return x.weight != y.weight ? x.weight < y.weight : (x.a != y.a ? x.a < y.a : x.b < y.b);
  });
  // Tunnels and caverns draw their shapes from streams of their own, so the
  // adaptive steps below take the same shapes at any resolution.
  const uint64_t shape_seed = rng.NextU64();
  const auto un = static_cast<uint64_t>(n);
  auto tunnel = [&](const Edge& e) {
    Rng r = Rng::Derive(shape_seed, static_cast<uint64_t>(e.a) * un + static_cast<uint64_t>(e.b));
    CarveTunnel(cv, r, nodes[e.a], nodes[e.b]);
  };
  auto cavern = [&](int node) {
    Rng r = Rng::Derive(shape_seed, un * un + static_cast<uint64_t>(node));
    CarveCavern(cv, r, nodes[node]);
  };
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<Edge> extra;
  for (const Edge& e : edges) {
    const int ra = FindRoot(parent, e.a), rb = FindRoot(parent, e.b);
    if (ra == rb) {
      extra.push_back(e);
      continue;
    }
    parent[ra] = rb;
    tunnel(e);
  }
  // Junctions the candidate edges leave apart (e.g. the start in its corner)
  // join the start's network through their shortest link.
  while (true) {
    const int home = FindRoot(parent, 0);
    int best_a = -1, best_b = -1;
    double best = 0.0;
    for (int a = 0; a < n; ++a) {
      if (FindRoot(parent, a) != home) continue;
      for (int b = 0; b < n; ++b) {
        if (FindRoot(parent, b) == home) continue;
        const double d = (nodes[a] - nodes[b]).squaredNorm();
        if (best_a < 0 || d < best) {
          best = d;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (best_a < 0) break;
    parent[FindRoot(parent, best_b)] = home;
    tunnel({0.0, std::min(best_a, best_b), std::max(best_a, best_b)});
  }
  const double hs = 3.0;
  cv.FillRect({start.x() - hs, start.y() - hs, start.x() + hs, start.y() + hs}, kFreeV);
  std::vector<int> cavern_nodes(static_cast<size_t>(n - 1));
  std::iota(cavern_nodes.begin(), cavern_nodes.end(), 1);
  for (size_t i = cavern_nodes.size(); i > 1; --i) std::swap(cavern_nodes[i - 1], cavern_nodes[rng.UniformInt(i)]);
  size_t next_cavern = 0;
  const size_t first_caverns = 3 + rng.UniformInt(3);
  for (; next_cavern < std::min(first_caverns, cavern_nodes.size()); ++next_cavern) cavern(cavern_nodes[next_cavern]);
  cv.DrawBorder();

  // Loops up to the target, then more caverns if still short of it. A loop
  // edge that would run inside an existing tunnel is skipped.
  const size_t max_loops = static_cast<size_t>(n) / 5 + 2;
  size_t loops = 0;
  for (const Edge& e : extra) {
    if (cv.OccupiedFraction() <= kTarget || loops >= max_loops) break;
    const Vector2d a = nodes[e.a], b = nodes[e.b];
    if (cv.FreeAt(a + 0.5 * (b - a)) || cv.FreeAt(a + 0.3 * (b - a)) || cv.FreeAt(a + 0.7 * (b - a))) continue;
    tunnel(e);
    ++loops;
  }
  for (; cv.OccupiedFraction() > kTarget + 0.01 && next_cavern < cavern_nodes.size(); ++next_cavern)
    cavern(cavern_nodes[next_cavern]);
  RemoveSmallIslands(cv, 3.0);
  (*stats)["junctions"] = n;
  (*stats)["tunnels"] = n - 1 + static_cast<double>(loops);  // a spanning tree, plus the loops
  (*stats)["loops"] = static_cast<double>(loops);
  (*stats)["caverns"] = static_cast<double>(next_cavern);
}

}  // namespace

std::vector<std::string> WorldKinds() { return Kinds(); }

double DefaultResolution(const std::string& kind) {
  KindIndex(kind);
  return kind == "urban" ? 0.25 : 0.5;
}

GeneratedWorld GenerateWorld(const std::string& kind, uint64_t seed, double resolution_m) {
  const uint64_t k = KindIndex(kind);
  if (!std::isfinite(resolution_m))
    throw std::invalid_argument("GenerateWorld: resolution_m must be a finite number of metres (<= 0 for the default)");
  const double res = resolution_m > 0.0 ? resolution_m : DefaultResolution(kind);
  if (res < kMinResolutionM || res > kMaxResolutionM)
    throw std::invalid_argument("GenerateWorld: resolution " + std::to_string(res) + " m is out of range; use " +
                                std::to_string(kMinResolutionM) + ".." + std::to_string(kMaxResolutionM) +
                                " m (or <= 0 for the default)");
  Rng rng = Rng::Derive(seed, k);
  GeneratedWorld world;
  world.kind = kind;
  Vector2d start(8.0, 8.0);
  Canvas cv = [&] {
    if (kind == "open") return Canvas(100.0, 100.0, res, kFreeV);
    if (kind == "forest") return Canvas(60.0, 60.0, res, kFreeV);
    if (kind == "urban") return Canvas(75.0, 50.0, res, kOccV);
    return Canvas(100.0, 100.0, res, kOccV);
  }();
  if (kind == "open") {
    world.suggested_speed_mps = 2.0;
  } else if (kind == "forest") {
    GenerateForest(cv, rng, start);
  } else if (kind == "urban") {
    start = GenerateUrban(cv, rng);
    world.suggested_diameter_m = 0.5;
  } else {
    GenerateTunnel(cv, rng, start, &world.stats);
  }
  Finalize(cv, start);

  GridGeometry g;
  g.width = cv.width();
  g.height = cv.height();
  g.resolution = res;
  world.truth = OccupancyGrid(g, Cell::kOccupied);
  world.truth.Assign(cv.cells());
  world.default_start = start;
  return world;
}

}  // namespace dexplore
