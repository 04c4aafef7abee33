#include "dexplore/world/world_generators.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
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
  static const std::vector<std::string> kinds{"open", "forest", "urban", "tunnel", "indoor"};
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
  // A wall of `wall_m` along the map edge, and at least its outermost cells.
  void DrawBorder(double wall_m = kBorderWallM) {
    const double w = width_m(), h = height_m();
    FillRect({0, 0, w, wall_m}, kOccV);
    FillRect({0, h - wall_m, w, h}, kOccV);
    FillRect({0, 0, wall_m, h}, kOccV);
    FillRect({w - wall_m, 0, w, h}, kOccV);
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

// Start square (side start_clear_m, 0 = none) free, border occupied,
// unreachable free pockets filled.
void Finalize(Canvas& cv, const Vector2d& start, double start_clear_m = kStartAreaM, double border_m = kBorderWallM) {
  const double h = 0.5 * start_clear_m;
  if (h > 0) cv.FillRect({start.x() - h, start.y() - h, start.x() + h, start.y() + h}, kFreeV);
  cv.DrawBorder(border_m);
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


// ---------------------------------------------------------------- indoor

// A building floor: free rectangles (corridors, rooms, the hall) separated by
// walls of one thickness, carved out of a solid canvas.
constexpr double kIndoorExteriorWallM = 0.2;
constexpr double kIndoorMinWallM = 0.12;  // thicker than the coarsest indoor cell (0.1 m): no holes
constexpr double kIndoorMaxWallM = 0.2;
constexpr double kIndoorMaxResolutionM = 0.1;
constexpr double kIndoorMinSideM = 10.0, kIndoorMaxSideM = 200.0;
constexpr double kDoorMinM = 0.8, kDoorMaxM = 1.2;
constexpr double kDoorMarginM = 0.2;        // door jamb to the nearest wall corner
constexpr double kMinBlockM = 3.5;          // a block between corridors, either side (>= the hall)
constexpr double kMaxBlockM = 16.0;         // longer blocks are split by another corridor
constexpr double kHallMinM = 3.5;           // the start hall, either side
constexpr double kMinRoomM = 2.5, kMaxRoomM = 6.0, kBigRoomM = 9.0;
constexpr double kFurnitureGapM = 0.6;      // clear gap around furniture: ~3 TurtleBot3 diameters
constexpr double kDoorZoneDepthM = 1.0;     // kept clear of furniture inside a door

// The indoor team the suggested duration is sized for: five TurtleBot3 Burgers.
constexpr double kIndoorRobots = 5.0, kIndoorSpeedMps = 0.22, kIndoorDiameterM = 0.21, kIndoorLidarRangeM = 1.5;
// Travel per unit of ideal sweep (docs/worlds.md): x2 because rooms and dead
// ends are left the way they were entered (a depth-first walk drives every
// passage twice), x1.5 because walls cut the 2 x range swath down to the
// corridor or room in view: 3 from the floor plan. That proved short (at 550 s
// only 3-5 of 10 runs of the best methods reached 95 %, any method), and the
// default must let the team finish: 5 (950 s at the default 30 x 20 m).
constexpr double kIndoorTravelFactor = 5.0;

struct Space {
  enum Kind { kCorridor, kRoom, kHall };
  Rect r;
  Kind kind;
  bool reached = false;
};

// A region still to be split, and which corridor (index into spaces, -1:
// the exterior wall) lies beyond each of its sides, one wall away.
struct Region {
  Rect r;
  int left, right, bottom, top;
};

struct IndoorPlan {
  double t = 0.15;  // wall thickness
  std::vector<Space> spaces;
  std::vector<Rect> carve;       // free: corridor joins and doors
  std::vector<Rect> blocks;      // leaves of the corridor split, to fill with rooms
  int corridor_joins = 0, dead_ends = 0;
};

// Splits a region by a corridor across its long side (or, if that corridor
// would meet no other corridor, across the short side) until blocks are at
// most kMaxBlockM long; `force` splits the whole floor at least once.
void SplitFloor(const Region& reg, Rng& rng, IndoorPlan& plan, bool force) {
  const double t = plan.t;
  const double roll = rng.Uniform();
  const double cw = rng.Uniform(1.2, 1.8);
  const double frac = rng.Uniform(0.35, 0.65);
  const Rect& r = reg.r;
  const bool first = plan.spaces.empty();
  // A vertical corridor (cut at x) meets reg.bottom / reg.top at its ends.
  auto can_cut = [&](bool vertical) {
    const double len = vertical ? r.w() : r.h();
    const bool meets = vertical ? (reg.bottom >= 0 || reg.top >= 0) : (reg.left >= 0 || reg.right >= 0);
    return len >= 2 * kMinBlockM + cw + 2 * t && (meets || first);
  };
  const bool long_x = r.w() >= r.h();
  int cut = -1;  // 1: vertical corridor, 0: horizontal
  if (can_cut(long_x)) cut = long_x ? 1 : 0;
  else if (can_cut(!long_x)) cut = long_x ? 0 : 1;
  const double len = std::max(r.w(), r.h());
  const bool want = force || len > kMaxBlockM || (len > 2 * kMinBlockM + cw + 2 * t + 2.0 && roll < 0.25);
  if (cut < 0 || !want) {
    plan.blocks.push_back(r);
    return;
  }
  const bool vertical = cut == 1;
  const double lo = vertical ? r.x0 : r.y0, hi = vertical ? r.x1 : r.y1;
  const double span = hi - lo;
  const double pos = std::clamp(lo + span * frac, lo + kMinBlockM + t + 0.5 * cw, hi - kMinBlockM - t - 0.5 * cw);
  const double a = pos - 0.5 * cw, b = pos + 0.5 * cw;
  const int id = static_cast<int>(plan.spaces.size());
  constexpr double e = 0.01;  // overlap into the spaces a cut joins
  if (vertical) {
    plan.spaces.push_back({{a, r.y0, b, r.y1}, Space::kCorridor});
    for (int end : {reg.bottom, reg.top}) {
      if (end < 0) {
        ++plan.dead_ends;
        continue;
      }
      ++plan.corridor_joins;
      plan.carve.push_back(end == reg.bottom ? Rect{a, r.y0 - t - e, b, r.y0 + e} : Rect{a, r.y1 - e, b, r.y1 + t + e});
    }
    SplitFloor({{r.x0, r.y0, a - t, r.y1}, reg.left, id, reg.bottom, reg.top}, rng, plan, false);
    SplitFloor({{b + t, r.y0, r.x1, r.y1}, id, reg.right, reg.bottom, reg.top}, rng, plan, false);
  } else {
    plan.spaces.push_back({{r.x0, a, r.x1, b}, Space::kCorridor});
    for (int end : {reg.left, reg.right}) {
      if (end < 0) {
        ++plan.dead_ends;
        continue;
      }
      ++plan.corridor_joins;
      plan.carve.push_back(end == reg.left ? Rect{r.x0 - t - e, a, r.x0 + e, b} : Rect{r.x1 - e, a, r.x1 + t + e, b});
    }
    SplitFloor({{r.x0, r.y0, r.x1, a - t}, reg.left, reg.right, reg.bottom, id}, rng, plan, false);
    SplitFloor({{r.x0, b + t, r.x1, r.y1}, reg.left, reg.right, id, reg.top}, rng, plan, false);
  }
}

// Splits a block into rooms 2.5-6 m a side, with now and then a big one (up to 9 m).
void SplitRooms(const Rect& r, Rng& rng, double t, std::vector<Rect>& rooms) {
  const double roll = rng.Uniform();
  const double frac = rng.Uniform(0.3, 0.7);
  const bool split_x = r.w() >= r.h();
  const double len = split_x ? r.w() : r.h();
  const double lo = split_x ? r.x0 : r.y0;
  const bool can = len >= 2 * kMinRoomM + t;
  const bool big = roll < 0.12 && len <= kBigRoomM;
  if (!can || big || (len <= kMaxRoomM && roll >= 0.45)) {
    rooms.push_back(r);
    return;
  }
  const double pos = std::clamp(lo + len * frac, lo + kMinRoomM, lo + len - kMinRoomM - t);
  if (split_x) {
    SplitRooms({r.x0, r.y0, pos, r.y1}, rng, t, rooms);
    SplitRooms({pos + t, r.y0, r.x1, r.y1}, rng, t, rooms);
  } else {
    SplitRooms({r.x0, r.y0, r.x1, pos}, rng, t, rooms);
    SplitRooms({r.x0, pos + t, r.x1, r.y1}, rng, t, rooms);
  }
}

// The wall two free rectangles share (one wall thickness apart): the span
// along it and the cut that opens it over [a, b].
struct SharedWall {
  bool vertical;   // the wall runs along y
  double lo, hi;   // its extent along the wall, shared by both sides
  double w0, w1;   // its extent across
};

bool FindSharedWall(const Rect& p, const Rect& q, double t, SharedWall* out) {
  constexpr double kTol = 1e-6;
  auto overlap = [](double a0, double a1, double b0, double b1) { return std::make_pair(std::max(a0, b0), std::min(a1, b1)); };
  if (std::abs(p.x1 + t - q.x0) < kTol || std::abs(q.x1 + t - p.x0) < kTol) {
    const auto [lo, hi] = overlap(p.y0, p.y1, q.y0, q.y1);
    const double w0 = std::abs(p.x1 + t - q.x0) < kTol ? p.x1 : q.x1;
    *out = {true, lo, hi, w0, w0 + t};
    return hi > lo;
  }
  if (std::abs(p.y1 + t - q.y0) < kTol || std::abs(q.y1 + t - p.y0) < kTol) {
    const auto [lo, hi] = overlap(p.x0, p.x1, q.x0, q.x1);
    const double w0 = std::abs(p.y1 + t - q.y0) < kTol ? p.y1 : q.y1;
    *out = {false, lo, hi, w0, w0 + t};
    return hi > lo;
  }
  return false;
}

struct Door {
  int a, b;       // the spaces it joins
  double width;   // metres
  Rect cut;       // the wall cells it clears (a little into both spaces)
};

void GenerateIndoor(Canvas& cv, Rng& rng, Vector2d* start, std::map<std::string, double>* stats) {
  const double w = cv.width_m(), h = cv.height_m();
  IndoorPlan plan;
  plan.t = rng.Uniform(kIndoorMinWallM, kIndoorMaxWallM);
  const double t = plan.t;
  const double x = kIndoorExteriorWallM;
  // Streams of their own, so the furniture of one room does not move the next.
  Rng floor_rng(rng.NextU64()), room_rng(rng.NextU64()), door_rng(rng.NextU64());
  const uint64_t furniture_seed = rng.NextU64();

  SplitFloor({{x, x, w - x, h - x}, -1, -1, -1, -1}, floor_rng, plan, true);
  const int corridors = static_cast<int>(plan.spaces.size());

  // The hall: a corner of a block on a corridor (on two, where a block has
  // such a corner), furniture-free, where the team starts.
  struct Corner {
    size_t block;
    int cx, cy;  // 0: the low side, 1: the high side
  };
  auto borders_corridor = [&](const Rect& r, int side) {  // side: 0 left, 1 right, 2 bottom, 3 top
    for (int c = 0; c < corridors; ++c) {
      SharedWall sw;
      const Rect& q = plan.spaces[c].r;
      if (!FindSharedWall(r, q, t, &sw)) continue;
      const bool on_side = sw.vertical ? (side == 0 ? q.x1 < r.x0 : side == 1 && q.x0 > r.x1)
                                       : (side == 2 ? q.y1 < r.y0 : side == 3 && q.y0 > r.y1);
      if (on_side) return true;
    }
    return false;
  };
  std::vector<Corner> two, one;
  for (size_t i = 0; i < plan.blocks.size(); ++i) {
    const Rect& b = plan.blocks[i];
    if (b.w() < kHallMinM || b.h() < kHallMinM) continue;
    for (int cx : {0, 1})
      for (int cy : {0, 1}) {
        const int n = borders_corridor(b, cx) + borders_corridor(b, 2 + cy);
        if (n == 2) two.push_back({i, cx, cy});
        if (n >= 1) one.push_back({i, cx, cy});
      }
  }
  const std::vector<Corner>& pool = two.empty() ? one : two;
  if (pool.empty()) throw std::logic_error("indoor generator: no block fits the start hall");
  const Corner hc = pool[room_rng.UniformInt(pool.size())];
  const Rect hb = plan.blocks[hc.block];
  double hw = std::min(hb.w(), room_rng.Uniform(4.0, 6.5)), hh = std::min(hb.h(), room_rng.Uniform(4.0, 6.5));
  if (hb.w() - hw - t < kMinRoomM) hw = hb.w();
  if (hb.h() - hh - t < kMinRoomM) hh = hb.h();
  const Rect hall{hc.cx == 0 ? hb.x0 : hb.x1 - hw, hc.cy == 0 ? hb.y0 : hb.y1 - hh,
                  hc.cx == 0 ? hb.x0 + hw : hb.x1, hc.cy == 0 ? hb.y0 + hh : hb.y1};
  std::vector<Rect> room_blocks;
  for (size_t i = 0; i < plan.blocks.size(); ++i)
    if (i != hc.block) room_blocks.push_back(plan.blocks[i]);
  if (hw < hb.w())  // beside the hall, the block's full height
    room_blocks.push_back(hc.cx == 0 ? Rect{hall.x1 + t, hb.y0, hb.x1, hb.y1} : Rect{hb.x0, hb.y0, hall.x0 - t, hb.y1});
  if (hh < hb.h())  // above or below it, the hall's width
    room_blocks.push_back(hc.cy == 0 ? Rect{hall.x0, hall.y1 + t, hall.x1, hb.y1} : Rect{hall.x0, hb.y0, hall.x1, hall.y0 - t});
  const int hall_id = static_cast<int>(plan.spaces.size());
  plan.spaces.push_back({hall, Space::kHall});
  for (const Rect& b : room_blocks) {
    std::vector<Rect> rooms;
    SplitRooms(b, room_rng, t, rooms);
    for (const Rect& r : rooms) plan.spaces.push_back({r, Space::kRoom});
  }
  const int n = static_cast<int>(plan.spaces.size());

  // Doors: every room opens onto a corridor where it borders one, else onto a
  // neighbour already reached; the hall onto every corridor it borders; then
  // some rooms get a second door (the loops).
  std::vector<std::vector<std::pair<int, SharedWall>>> walls(static_cast<size_t>(n));
  for (int i = corridors; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      SharedWall sw;
      if (j != i && FindSharedWall(plan.spaces[i].r, plan.spaces[j].r, t, &sw) &&
          sw.hi - sw.lo >= kDoorMaxM + 2 * kDoorMarginM)
        walls[i].push_back({j, sw});
    }
  std::vector<Door> doors;
  auto has_door = [&](int i, int j) {
    for (const Door& d : doors)
      if ((d.a == i && d.b == j) || (d.a == j && d.b == i)) return true;
    return false;
  };
  auto add_door = [&](int i, const std::pair<int, SharedWall>& wall) {
    const SharedWall& sw = wall.second;
    const double dw = door_rng.Uniform(kDoorMinM, kDoorMaxM);
    const double a = door_rng.Uniform(sw.lo + kDoorMarginM, sw.hi - kDoorMarginM - dw);
    constexpr double e = 0.01;
    const Rect cut = sw.vertical ? Rect{sw.w0 - e, a, sw.w1 + e, a + dw} : Rect{a, sw.w0 - e, a + dw, sw.w1 + e};
    doors.push_back({i, wall.first, dw, cut});
    plan.spaces[i].reached = true;
  };
  auto pick = [&](int i, auto accept) {
    std::vector<size_t> options;
    for (size_t k = 0; k < walls[i].size(); ++k)
      if (accept(walls[i][k].first)) options.push_back(k);
    if (options.empty()) return false;
    add_door(i, walls[i][options[door_rng.UniformInt(options.size())]]);
    return true;
  };
  for (int c = 0; c < corridors; ++c) plan.spaces[c].reached = true;
  for (const auto& wall : walls[hall_id])
    if (wall.first < corridors) add_door(hall_id, wall);
  for (int i = corridors; i < n; ++i)
    if (i != hall_id) pick(i, [&](int j) { return j < corridors; });
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = corridors; i < n; ++i)
      if (!plan.spaces[i].reached)
        changed |= pick(i, [&](int j) { return plan.spaces[j].reached; });
  }
  for (int i = corridors; i < n; ++i) {
    const double p = i == hall_id ? 0.5 : 0.3;
    if (!plan.spaces[i].reached || door_rng.Uniform() >= p) continue;
    pick(i, [&](int j) { return plan.spaces[j].reached && !has_door(i, j); });
  }

  // Carve: corridors, their joins, rooms, doors; then furniture.
  for (const Space& s : plan.spaces)
    if (s.reached || s.kind == Space::kCorridor) cv.FillRect(s.r, kFreeV);
  for (const Rect& r : plan.carve) cv.FillRect(r, kFreeV);
  for (const Door& d : doors) cv.FillRect(d.cut, kFreeV);

  int furniture = 0;
  for (int i = corridors; i < n; ++i) {
    const Space& s = plan.spaces[i];
    if (s.kind != Space::kRoom || !s.reached) continue;
    const Rect& r = s.r;
    std::vector<Rect> keep_out;  // inside each door
    for (const Door& d : doors) {
      if (d.a != i && d.b != i) continue;
      const bool vertical = d.cut.h() > d.cut.w();
      const Rect& c = d.cut;
      keep_out.push_back(vertical ? Rect{c.x0 - kDoorZoneDepthM, c.y0 - 0.3, c.x1 + kDoorZoneDepthM, c.y1 + 0.3}
                                  : Rect{c.x0 - 0.3, c.y0 - kDoorZoneDepthM, c.x1 + 0.3, c.y1 + kDoorZoneDepthM});
    }
    Rng frng = Rng::Derive(furniture_seed, static_cast<uint64_t>(i));
    const double g = kFurnitureGapM;
    const int wanted = static_cast<int>(r.w() * r.h() / 5.0) + static_cast<int>(frng.UniformInt(2));
    std::vector<Rect> placed;
    for (int attempt = 0; attempt < 40 && static_cast<int>(placed.size()) < wanted; ++attempt) {
      Rect f;
      if (frng.Uniform() < 0.5) {  // a shelf against one wall, clear of the walls beside it
        const int side = static_cast<int>(frng.UniformInt(4));
        const double depth = frng.Uniform(0.3, 0.5);
        const double along = side < 2 ? r.h() : r.w();
        const double length = frng.Uniform(0.8, 2.0);
        if (along - 2 * g < length) continue;
        const double p = frng.Uniform(g, along - g - length);
        if (side == 0) f = {r.x0, r.y0 + p, r.x0 + depth, r.y0 + p + length};
        else if (side == 1) f = {r.x1 - depth, r.y0 + p, r.x1, r.y0 + p + length};
        else if (side == 2) f = {r.x0 + p, r.y0, r.x0 + p + length, r.y0 + depth};
        else f = {r.x0 + p, r.y1 - depth, r.x0 + p + length, r.y1};
      } else {  // a table, clear of every wall
        double fw = frng.Uniform(0.6, 1.6), fh = frng.Uniform(0.6, 1.2);
        if (frng.Uniform() < 0.5) std::swap(fw, fh);
        if (r.w() - 2 * g < fw || r.h() - 2 * g < fh) continue;
        const double fx = frng.Uniform(r.x0 + g, r.x1 - g - fw), fy = frng.Uniform(r.y0 + g, r.y1 - g - fh);
        f = {fx, fy, fx + fw, fy + fh};
      }
      const Rect grown{f.x0 - g, f.y0 - g, f.x1 + g, f.y1 + g};
      bool ok = true;
      for (const Rect& k : keep_out) ok = ok && !f.Intersects(k);
      for (const Rect& o : placed) ok = ok && !grown.Intersects(o);
      if (!ok) continue;
      placed.push_back(f);
    }
    for (const Rect& f : placed) cv.FillRect(f, kOccV);
    furniture += static_cast<int>(placed.size());
  }

  *start = Vector2d(0.5 * (hall.x0 + hall.x1), 0.5 * (hall.y0 + hall.y1));
  int rooms = 0;
  for (int i = corridors; i < n; ++i) rooms += plan.spaces[i].reached;
  double corridor_length = 0.0, dmin = kDoorMaxM, dmax = kDoorMinM;
  for (int c = 0; c < corridors; ++c) corridor_length += std::max(plan.spaces[c].r.w(), plan.spaces[c].r.h());
  for (const Door& d : doors) {
    dmin = std::min(dmin, d.width);
    dmax = std::max(dmax, d.width);
  }
  // Independent cycles of the graph of spaces (corridors, reached rooms)
  // joined by doors and corridor joins: edges - nodes + 1 (it is connected).
  const int edges = static_cast<int>(doors.size()) + plan.corridor_joins;
  (*stats)["rooms"] = rooms;
  (*stats)["doors"] = static_cast<double>(doors.size());
  (*stats)["door_width_min_m"] = dmin;
  (*stats)["door_width_max_m"] = dmax;
  (*stats)["loops"] = edges - (corridors + rooms) + 1;
  (*stats)["corridors"] = corridors;
  (*stats)["corridor_length_m"] = corridor_length;
  (*stats)["dead_ends"] = plan.dead_ends;
  (*stats)["furniture"] = furniture;
  (*stats)["wall_thickness_m"] = t;
  (*stats)["hall_area_m2"] = hall.w() * hall.h();
}

}  // namespace

std::vector<std::string> WorldKinds() { return Kinds(); }

double DefaultResolution(const std::string& kind) {
  KindIndex(kind);
  if (kind == "indoor") return 0.05;
  return kind == "urban" ? 0.25 : 0.5;
}

Eigen::Vector2d DefaultWorldSize(const std::string& kind) {
  KindIndex(kind);
  if (kind == "forest") return {60.0, 60.0};
  if (kind == "urban") return {75.0, 50.0};
  if (kind == "indoor") return {30.0, 20.0};
  return {100.0, 100.0};
}

namespace {
std::string Metres(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

void CheckWorldSize(const std::string& kind, const Eigen::Vector2d& size_m) {
  KindIndex(kind);
  if (size_m.x() == 0.0 && size_m.y() == 0.0) return;
  const std::string given = Metres(size_m.x()) + "x" + Metres(size_m.y()) + " m";
  if (kind != "indoor")
    throw std::invalid_argument("world size " + given + ": only indoor worlds take a size, " + kind +
                                " is " + Metres(DefaultWorldSize(kind).x()) + "x" +
                                Metres(DefaultWorldSize(kind).y()) + " m; drop the size (--world-size, world_size_m)");
  for (double side : {size_m.x(), size_m.y()})
    if (!std::isfinite(side) || side < kIndoorMinSideM || side > kIndoorMaxSideM)
      throw std::invalid_argument("world size " + given + " is out of range; give each side " +
                                  Metres(kIndoorMinSideM) + ".." + Metres(kIndoorMaxSideM) +
                                  " m, e.g. 15x10 (an apartment) to 60x40 (an office floor)");
}

double SuggestedDurationS(const std::string& kind, const Eigen::Vector2d& size_m) {
  CheckWorldSize(kind, size_m);
  if (kind != "indoor") return 450.0;
  const Eigen::Vector2d size = size_m.x() > 0.0 ? size_m : DefaultWorldSize(kind);
  const double sweep_m2_per_s = kIndoorRobots * kIndoorSpeedMps * 2.0 * kIndoorLidarRangeM;
  const double t = kIndoorTravelFactor * size.x() * size.y() / sweep_m2_per_s;
  return std::max(450.0, 50.0 * std::ceil(t / 50.0 - 1e-9));
}

GeneratedWorld GenerateWorld(const std::string& kind, uint64_t seed, double resolution_m, const Eigen::Vector2d& size_m) {
  const uint64_t k = KindIndex(kind);
  if (!std::isfinite(resolution_m))
    throw std::invalid_argument("GenerateWorld: resolution_m must be a finite number of metres (<= 0 for the default)");
  const double res = resolution_m > 0.0 ? resolution_m : DefaultResolution(kind);
  if (res < kMinResolutionM || res > kMaxResolutionM)
    throw std::invalid_argument("GenerateWorld: resolution " + std::to_string(res) + " m is out of range; use " +
                                std::to_string(kMinResolutionM) + ".." + std::to_string(kMaxResolutionM) +
                                " m (or <= 0 for the default)");
  if (kind == "indoor" && res > kIndoorMaxResolutionM + 1e-12)
    throw std::invalid_argument("GenerateWorld: resolution " + Metres(res) + " m is too coarse for an indoor world "
                                "(walls 0.12-0.2 m thick); use " + Metres(kMinResolutionM) + ".." +
                                Metres(kIndoorMaxResolutionM) + " m (or <= 0 for the default 0.05 m)");
  CheckWorldSize(kind, size_m);
  Rng rng = Rng::Derive(seed, k);
  GeneratedWorld world;
  world.kind = kind;
  world.suggested_duration_s = SuggestedDurationS(kind, size_m);
  Vector2d start(8.0, 8.0);
  const Eigen::Vector2d size = size_m.x() > 0.0 ? size_m : DefaultWorldSize(kind);
  Canvas cv(size.x(), size.y(), res, kind == "open" || kind == "forest" ? kFreeV : kOccV);
  if (kind == "indoor") {
    GenerateIndoor(cv, rng, &start, &world.stats);
    world.suggested_speed_mps = kIndoorSpeedMps;
    world.suggested_diameter_m = kIndoorDiameterM;
  } else if (kind == "open") {
    world.suggested_speed_mps = 2.0;
  } else if (kind == "forest") {
    GenerateForest(cv, rng, start);
  } else if (kind == "urban") {
    start = GenerateUrban(cv, rng);
    world.suggested_diameter_m = 0.5;
  } else {
    GenerateTunnel(cv, rng, start, &world.stats);
  }
  if (kind == "indoor") {
    // The hall is the start area; the outer wall is the building's own.
    Finalize(cv, start, 0.0, kIndoorExteriorWallM);
    int64_t free_cells = 0;
    for (uint8_t v : cv.cells()) free_cells += v == kFreeV;
    world.stats["free_area_m2"] = static_cast<double>(free_cells) * res * res;
  } else {
    Finalize(cv, start);
  }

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
