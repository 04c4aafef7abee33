#include "dexplore/planners/rrt_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dexplore/map/grid_traversal.h"

namespace dexplore {

SegmentResult CheckSegment(const OccupancyGrid& belief, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           Eigen::Vector2d* first_unknown) {
  // Exact cell traversal: fixed-step sampling would slip through the corner
  // between two occupied cells into an obstacle's unknown inside.
  const GridGeometry& g = belief.geometry();
  if (!g.Contains(a) || !g.Contains(b)) return SegmentResult::kBlocked;
  const double length = (b - a).norm();
  const auto blocks = [&](const TraversedCell& c) {
    return !g.InBounds(c.x, c.y) || belief.at(c.x, c.y) == Cell::kOccupied;
  };
  GridTraversal walk = GridTraversal::Segment(g, a, b);
  TraversedCell cell;
  walk.Next(&cell);  // the start cell is not checked
  while (walk.Next(&cell)) {
    if (blocks(cell)) return SegmentResult::kBlocked;
    if (belief.at(cell.x, cell.y) == Cell::kFree) continue;
    // Unknown. If it is the first side cell of a corner, an occupied second
    // side still blocks the corner.
    if (cell.entry == CellEntry::kCornerSide) {
      TraversedCell other;
      if (walk.Next(&other) && other.entry == CellEntry::kCornerSide && blocks(other)) return SegmentResult::kBlocked;
    }
    if (first_unknown) {
      const double nudge = 1e-6 * g.resolution;  // metres into the unknown cell
      *first_unknown = a + (b - a) * (std::min(length, cell.enter + nudge) / length);
    }
    return SegmentResult::kUnknown;
  }
  return SegmentResult::kFree;
}

RrtTree::RrtTree(const GridGeometry& geometry, double bucket_m) : geometry_(geometry), bucket_m_(bucket_m) {
  if (!(bucket_m > 0.0) || !std::isfinite(bucket_m))
    throw std::invalid_argument("RrtTree: bucket_m must be a positive number of metres");
  buckets_x_ = std::max(1, static_cast<int>(std::ceil(geometry.width * geometry.resolution / bucket_m)));
  buckets_y_ = std::max(1, static_cast<int>(std::ceil(geometry.height * geometry.resolution / bucket_m)));
  buckets_.resize(static_cast<size_t>(buckets_x_) * static_cast<size_t>(buckets_y_));
}

int RrtTree::BucketOf(const Eigen::Vector2d& p) const {
  const int bx = std::clamp(static_cast<int>(std::floor((p.x() - geometry_.origin.x()) / bucket_m_)), 0, buckets_x_ - 1);
  const int by = std::clamp(static_cast<int>(std::floor((p.y() - geometry_.origin.y()) / bucket_m_)), 0, buckets_y_ - 1);
  return by * buckets_x_ + bx;
}

void RrtTree::Add(const Eigen::Vector2d& p) {
  const int b = BucketOf(p);
  auto& bucket = buckets_[static_cast<size_t>(b)];
  if (bucket.empty()) used_buckets_.push_back(b);
  bucket.push_back(static_cast<int32_t>(vertices_.size()));
  vertices_.push_back(p);
}

void RrtTree::Reset(const Eigen::Vector2d& root) {
  for (const int32_t b : used_buckets_) buckets_[static_cast<size_t>(b)].clear();
  used_buckets_.clear();
  vertices_.clear();
  Add(root);
}

int RrtTree::Nearest(const Eigen::Vector2d& p) const {
  if (vertices_.empty()) return -1;
  const int home = BucketOf(p);
  const int hx = home % buckets_x_, hy = home / buckets_x_;
  const int max_ring = std::max(buckets_x_, buckets_y_);
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring <= max_ring; ++ring) {
    for (int by = hy - ring; by <= hy + ring; ++by) {
      if (by < 0 || by >= buckets_y_) continue;
      const bool edge_row = by == hy - ring || by == hy + ring;
      const int step = edge_row ? 1 : 2 * ring;
      for (int bx = hx - ring; bx <= hx + ring; bx += std::max(step, 1)) {
        if (bx < 0 || bx >= buckets_x_) continue;
        for (const int32_t v : buckets_[static_cast<size_t>(by * buckets_x_ + bx)]) {
          const double d2 = (vertices_[static_cast<size_t>(v)] - p).squaredNorm();
          if (d2 < best_d2 || (d2 == best_d2 && v < best)) {
            best_d2 = d2;
            best = v;
          }
        }
      }
    }
    // Every vertex in a farther ring is at least `ring` buckets away from p.
    const double reach = ring * bucket_m_;
    if (best >= 0 && best_d2 <= reach * reach) break;
  }
  return best;
}

ExtendResult RrtTree::Extend(const OccupancyGrid& belief, double eta_m, Rng& rng, Eigen::Vector2d* frontier_point) {
  const double x = geometry_.origin.x() + rng.Uniform() * geometry_.width * geometry_.resolution;
  const double y = geometry_.origin.y() + rng.Uniform() * geometry_.height * geometry_.resolution;
  return ExtendToward(belief, Eigen::Vector2d(x, y), eta_m, frontier_point);
}

ExtendResult RrtTree::ExtendToward(const OccupancyGrid& belief, const Eigen::Vector2d& sample, double eta_m,
                                   Eigen::Vector2d* frontier_point) {
  const int near = Nearest(sample);
  if (near < 0) return ExtendResult::kNone;
  const Eigen::Vector2d from = vertices_[static_cast<size_t>(near)];
  const Eigen::Vector2d offset = sample - from;
  const double length = offset.norm();
  if (length < 1e-9) return ExtendResult::kNone;
  const Eigen::Vector2d to = length <= eta_m ? sample : Eigen::Vector2d(from + offset * (eta_m / length));
  Eigen::Vector2d unknown;
  switch (CheckSegment(belief, from, to, &unknown)) {
    case SegmentResult::kFree:
      Add(to);
      return ExtendResult::kAdded;
    case SegmentResult::kUnknown:
      if (frontier_point) *frontier_point = unknown;
      return ExtendResult::kFrontier;
    case SegmentResult::kBlocked:
      break;
  }
  return ExtendResult::kNone;
}

}  // namespace dexplore
