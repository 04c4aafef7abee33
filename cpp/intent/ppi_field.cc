#include "dexplore/intent/ppi_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace dexplore {

void PlanSupportPoints(const std::vector<Eigen::Vector2d>& waypoints, double spacing_m,
                       std::vector<PpiSupportPoint>* out, bool from_start) {
  const int first = from_start ? 0 : 1;  // the first waypoint with support
  const int n = static_cast<int>(waypoints.size());
  if (n <= first) return;
  if (n == first + 1) {
    out->push_back({waypoints[static_cast<size_t>(first)], first});
    return;
  }
  const int segments = n - 1;
  for (int k = first; k < segments; ++k) {
    const Eigen::Vector2d a = waypoints[static_cast<size_t>(k)];
    const Eigen::Vector2d d = waypoints[static_cast<size_t>(k) + 1] - a;
    const double length = d.norm();
    // Points at s = j * dp with s < length (a zero-length segment keeps its start).
    const int count = length > 0.0 ? static_cast<int>(std::ceil(length / spacing_m - 1e-9)) : 1;
    for (int j = 0; j < count; ++j) {
      const double s = j * spacing_m;
      out->push_back({length > 0.0 ? Eigen::Vector2d(a + d * (s / length)) : a, k});
    }
  }
  out->push_back({waypoints.back(), segments - 1});
}

std::vector<const PeerPlan*> FreshestPeerPlans(const std::vector<PeerPlan>& plans, int self_id, double now_s,
                                               double fresh_s) {
  // The plans by source, each source's in list order (a large team's store holds a plan
  // per peer, and a search of the sources so far for each was quadratic).
  std::vector<std::pair<int, size_t>> order;
  order.reserve(plans.size());
  for (size_t i = 0; i < plans.size(); ++i)
    if (plans[i].source_id != self_id && !plans[i].waypoints.empty()) order.emplace_back(plans[i].source_id, i);
  std::sort(order.begin(), order.end());
  std::vector<const PeerPlan*> best;
  for (size_t a = 0; a < order.size();) {
    // The newest of the source's plans; of equal ones the first listed.
    const PeerPlan* newest = &plans[order[a].second];
    size_t b = a + 1;
    for (; b < order.size() && order[b].first == order[a].first; ++b) {
      const PeerPlan& p = plans[order[b].second];
      if (p.generation_time_s > newest->generation_time_s ||
          (p.generation_time_s == newest->generation_time_s && p.sequence > newest->sequence))
        newest = &p;
    }
    // Freshness is judged on the newest plan of a source only: an old plan
    // never stands in for a newer stale one.
    if (!(now_s - newest->generation_time_s > fresh_s)) best.push_back(newest);
    a = b;
  }
  return best;
}

double EvaluatePpi(const std::vector<PeerPlan>& plans, int self_id, double now_s, const PpiParams& params,
                   const Eigen::Vector2d& x) {
  double best = 0.0;
  std::vector<PpiSupportPoint> points;
  for (const PeerPlan* plan : FreshestPeerPlans(plans, self_id, now_s, params.fresh_s)) {
    points.clear();
    PlanSupportPoints(plan->waypoints, params.spacing_m, &points, params.from_start);
    for (const PpiSupportPoint& s : points) {
      const double v = std::exp(-params.lambda_s * s.segment) *
                       std::exp(-(x - s.q).squaredNorm() / (2.0 * params.sigma_m * params.sigma_m));
      best = std::max(best, v);
    }
  }
  return best;
}

PpiField::PpiField(const PpiParams& params) : params_(params) { params_.Validate(); }

// The support points of segment k sit at arc lengths s_j = j dp, j < count, with
// the same weight, so the strongest of them at x is the one nearest to x's
// projection onto the segment: one evaluation per cell and segment instead of
// one per cell and support point, with the same result.
int PpiField::Build(const GridGeometry& geometry, const std::vector<PeerPlan>& plans, int self_id, double now_s) {
  geometry_ = geometry;
  segments_.clear();
  const std::vector<const PeerPlan*> fresh = FreshestPeerPlans(plans, self_id, now_s, params_.fresh_s);
  plans_used_ = static_cast<int>(fresh.size());
  tiles_x_ = (geometry.width + kTileCells - 1) / kTileCells;
  tiles_y_ = (geometry.height + kTileCells - 1) / kTileCells;
  const size_t tiles = static_cast<size_t>(tiles_x_) * static_cast<size_t>(tiles_y_);
  tile_begin_.assign(tiles + 1, 0);
  tile_ids_.clear();
  if (values_.size() != static_cast<size_t>(geometry.size())) {
    values_.assign(static_cast<size_t>(geometry.size()), 0.0f);
    cell_built_.assign(static_cast<size_t>(geometry.size()), 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped: forget every cell
    std::fill(cell_built_.begin(), cell_built_.end(), 0u);
    epoch_ = 1;
  }
  cells_filled_ = 0;
  if (fresh.empty()) return 0;

  const double dp = params_.spacing_m;
  const double res = geometry.resolution;
  const double radius = params_.truncate_sigmas * params_.sigma_m;
  const auto add = [&](Segment seg) {
    if (!std::isfinite(seg.a.x()) || !std::isfinite(seg.a.y())) return;
    const Eigen::Vector2d b = seg.a + seg.u * (seg.dp * (seg.count - 1));
    const Eigen::Vector2d lo = seg.a.cwiseMin(b) - Eigen::Vector2d::Constant(radius);
    const Eigen::Vector2d hi = seg.a.cwiseMax(b) + Eigen::Vector2d::Constant(radius);
    const double fx0 = (lo.x() - geometry.origin.x()) / res, fx1 = (hi.x() - geometry.origin.x()) / res;
    const double fy0 = (lo.y() - geometry.origin.y()) / res, fy1 = (hi.y() - geometry.origin.y()) / res;
    if (fx1 < 0.0 || fy1 < 0.0 || fx0 >= geometry.width || fy0 >= geometry.height) return;
    seg.x0 = std::max(0, static_cast<int>(std::floor(fx0)));
    seg.x1 = std::min(geometry.width - 1, static_cast<int>(fx1));
    seg.y0 = std::max(0, static_cast<int>(std::floor(fy0)));
    seg.y1 = std::min(geometry.height - 1, static_cast<int>(fy1));
    segments_.push_back(seg);
    for (int ty = seg.y0 / kTileCells; ty <= seg.y1 / kTileCells; ++ty)
      for (int tx = seg.x0 / kTileCells; tx <= seg.x1 / kTileCells; ++tx)
        ++tile_begin_[static_cast<size_t>(ty * tiles_x_ + tx) + 1];
  };
  const int first = params_.from_start ? 0 : 1;  // the first waypoint with support (PlanSupportPoints)
  for (const PeerPlan* plan : fresh) {
    const auto& w = plan->waypoints;
    const int n = static_cast<int>(w.size());
    if (n <= first) continue;
    for (int k = first; k + 1 < n; ++k) {
      const Eigen::Vector2d d = w[static_cast<size_t>(k) + 1] - w[static_cast<size_t>(k)];
      const double length = d.norm();
      const int count = length > 0.0 ? static_cast<int>(std::ceil(length / dp - 1e-9)) : 1;
      add({w[static_cast<size_t>(k)], length > 0.0 ? Eigen::Vector2d(d / length) : Eigen::Vector2d::Zero(), dp, count,
           std::exp(-params_.lambda_s * k), 0, 0, 0, 0});
    }
    // The final waypoint closes the last segment (a lone waypoint: its own index).
    add({w.back(), Eigen::Vector2d::Zero(), dp, 1, std::exp(-params_.lambda_s * std::max(n - 2, first)), 0, 0, 0, 0});
  }
  // Each tile's segments in segment order, in one array (counted above, then placed).
  for (size_t t = 0; t < tiles; ++t) tile_begin_[t + 1] += tile_begin_[t];
  tile_ids_.resize(static_cast<size_t>(tile_begin_[tiles]));
  fill_.assign(tile_begin_.begin(), tile_begin_.end() - 1);
  for (size_t id = 0; id < segments_.size(); ++id) {
    const Segment& seg = segments_[id];
    for (int ty = seg.y0 / kTileCells; ty <= seg.y1 / kTileCells; ++ty)
      for (int tx = seg.x0 / kTileCells; tx <= seg.x1 / kTileCells; ++tx)
        tile_ids_[static_cast<size_t>(fill_[static_cast<size_t>(ty * tiles_x_ + tx)]++)] = static_cast<int32_t>(id);
  }
  return plans_used_;
}

void PpiField::FillCell(int x, int y) const {
  const GridGeometry& g = geometry_;
  const double res = g.resolution;
  const double radius = params_.truncate_sigmas * params_.sigma_m;
  const double r2 = radius * radius;
  const double inv2s2 = 1.0 / (2.0 * params_.sigma_m * params_.sigma_m);
  const int tile = (y / kTileCells) * tiles_x_ + x / kTileCells;
  float best = 0.0f;
  for (int32_t k = tile_begin_[static_cast<size_t>(tile)]; k < tile_begin_[static_cast<size_t>(tile) + 1]; ++k) {
    const Segment& seg = segments_[static_cast<size_t>(tile_ids_[static_cast<size_t>(k)])];
    if (x < seg.x0 || x > seg.x1 || y < seg.y0 || y > seg.y1) continue;
    const double py = g.origin.y() + (y + 0.5) * res - seg.a.y();
    const double px = g.origin.x() + (x + 0.5) * res - seg.a.x();
    const double t = px * seg.u.x() + py * seg.u.y();
    const double j = std::clamp(std::round(t / seg.dp), 0.0, static_cast<double>(seg.count - 1));
    const double qx = px - seg.u.x() * j * seg.dp, qy = py - seg.u.y() * j * seg.dp;
    const double d2 = qx * qx + qy * qy;
    if (d2 > r2) continue;
    const float v = static_cast<float>(seg.weight * std::exp(-d2 * inv2s2));
    if (v > best) best = v;
  }
  const size_t i = static_cast<size_t>(y) * static_cast<size_t>(g.width) + static_cast<size_t>(x);
  values_[i] = best;
  cell_built_[i] = epoch_;
  ++cells_filled_;
}

const std::vector<float>& PpiField::values() const {
  if (plans_used_ == 0) {
    std::fill(values_.begin(), values_.end(), 0.0f);
    return values_;
  }
  for (int y = 0; y < geometry_.height; ++y)
    for (int x = 0; x < geometry_.width; ++x) Cell(x, y);
  return values_;
}

double Exposure(const PpiField& field, const std::vector<Eigen::Vector2d>& positions) {
  double c = 0.0;
  for (const Eigen::Vector2d& p : positions) c += field.At(p);
  return c;
}

}  // namespace dexplore
