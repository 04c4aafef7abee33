#include "dexplore/intent/ppi_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dexplore {

namespace {
void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
bool Finite(double v) { return std::isfinite(v); }
}  // namespace

void PpiParams::Validate() const {
  Require(Finite(lambda_ppi) && lambda_ppi >= 0.0, "ppi.lambda_ppi must be a finite number >= 0");
  Require(Finite(sigma_m) && sigma_m > 0.0, "ppi.sigma_m must be positive (metres)");
  Require(Finite(lambda_s) && lambda_s >= 0.0, "ppi.lambda_s must be >= 0 (1/segment)");
  Require(Finite(spacing_m) && spacing_m > 0.0, "ppi.spacing_m must be positive (metres)");
  Require(Finite(fresh_s) && fresh_s >= 0.0, "ppi.fresh_s must be >= 0 (seconds)");
  Require(Finite(truncate_sigmas) && truncate_sigmas >= 1.0 && truncate_sigmas <= 10.0,
          "ppi.truncate_sigmas must be in [1, 10]");
}

void PlanSupportPoints(const std::vector<Eigen::Vector2d>& waypoints, double spacing_m,
                       std::vector<PpiSupportPoint>* out) {
  if (waypoints.empty()) return;
  if (waypoints.size() == 1) {
    out->push_back({waypoints[0], 0});
    return;
  }
  const int segments = static_cast<int>(waypoints.size()) - 1;
  for (int k = 0; k < segments; ++k) {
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
  std::vector<const PeerPlan*> best;
  for (const PeerPlan& p : plans) {
    if (p.source_id == self_id || p.waypoints.empty()) continue;
    auto it = std::find_if(best.begin(), best.end(), [&](const PeerPlan* b) { return b->source_id == p.source_id; });
    if (it == best.end()) {
      best.push_back(&p);
    } else if (p.generation_time_s > (*it)->generation_time_s ||
               (p.generation_time_s == (*it)->generation_time_s && p.sequence > (*it)->sequence)) {
      *it = &p;
    }
  }
  // Freshness is judged on the newest plan of a source only: an old plan
  // never stands in for a newer stale one.
  best.erase(std::remove_if(best.begin(), best.end(),
                            [&](const PeerPlan* p) { return now_s - p->generation_time_s > fresh_s; }),
             best.end());
  std::sort(best.begin(), best.end(), [](const PeerPlan* a, const PeerPlan* b) { return a->source_id < b->source_id; });
  return best;
}

double EvaluatePpi(const std::vector<PeerPlan>& plans, int self_id, double now_s, const PpiParams& params,
                   const Eigen::Vector2d& x) {
  double best = 0.0;
  std::vector<PpiSupportPoint> points;
  for (const PeerPlan* plan : FreshestPeerPlans(plans, self_id, now_s, params.fresh_s)) {
    points.clear();
    PlanSupportPoints(plan->waypoints, params.spacing_m, &points);
    for (const PpiSupportPoint& s : points) {
      const double v = std::exp(-params.lambda_s * s.segment) *
                       std::exp(-(x - s.q).squaredNorm() / (2.0 * params.sigma_m * params.sigma_m));
      best = std::max(best, v);
    }
  }
  return best;
}

PpiField::PpiField(const PpiParams& params) : params_(params) { params_.Validate(); }

int PpiField::Build(const GridGeometry& geometry, const std::vector<PeerPlan>& plans, int self_id, double now_s) {
  geometry_ = geometry;
  values_.assign(static_cast<size_t>(geometry.size()), 0.0f);
  const std::vector<const PeerPlan*> fresh = FreshestPeerPlans(plans, self_id, now_s, params_.fresh_s);
  plans_used_ = static_cast<int>(fresh.size());
  if (fresh.empty()) return 0;
  points_.clear();
  for (const PeerPlan* plan : fresh) PlanSupportPoints(plan->waypoints, params_.spacing_m, &points_);

  const double res = geometry.resolution;
  const double radius = params_.truncate_sigmas * params_.sigma_m;
  const double inv2s2 = 1.0 / (2.0 * params_.sigma_m * params_.sigma_m);
  const int reach = static_cast<int>(std::ceil(radius / res)) + 1;
  const size_t span = static_cast<size_t>(2 * reach + 1);
  gx_.resize(span);
  gy_.resize(span);
  const double r2 = radius * radius;
  for (const PpiSupportPoint& s : points_) {
    if (!std::isfinite(s.q.x()) || !std::isfinite(s.q.y())) continue;
    const double fx = (s.q.x() - geometry.origin.x()) / res, fy = (s.q.y() - geometry.origin.y()) / res;
    if (fx < -reach || fy < -reach || fx > geometry.width + reach || fy > geometry.height + reach) continue;
    const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
    const double weight = std::exp(-params_.lambda_s * s.segment);
    // Separable Gaussian: exp(-(dx^2 + dy^2) / 2s^2) = gx * gy; the weight goes into gy.
    for (int j = 0; j < static_cast<int>(span); ++j) {
      const double dx = (cx - reach + j + 0.5) * res + geometry.origin.x() - s.q.x();
      const double dy = (cy - reach + j + 0.5) * res + geometry.origin.y() - s.q.y();
      gx_[static_cast<size_t>(j)] = static_cast<float>(std::exp(-dx * dx * inv2s2));
      gy_[static_cast<size_t>(j)] = static_cast<float>(weight * std::exp(-dy * dy * inv2s2));
    }
    const int y0 = std::max(cy - reach, 0), y1 = std::min(cy + reach, geometry.height - 1);
    const int x0 = std::max(cx - reach, 0), x1 = std::min(cx + reach, geometry.width - 1);
    for (int y = y0; y <= y1; ++y) {
      const double dy = (y + 0.5) * res + geometry.origin.y() - s.q.y();
      const float gy = gy_[static_cast<size_t>(y - cy + reach)];
      float* row = values_.data() + static_cast<size_t>(y) * static_cast<size_t>(geometry.width);
      for (int x = x0; x <= x1; ++x) {
        const double dx = (x + 0.5) * res + geometry.origin.x() - s.q.x();
        if (dx * dx + dy * dy > r2) continue;
        const float v = gx_[static_cast<size_t>(x - cx + reach)] * gy;
        if (v > row[x]) row[x] = v;
      }
    }
  }
  return plans_used_;
}

double Exposure(const PpiField& field, const std::vector<Eigen::Vector2d>& positions) {
  double c = 0.0;
  for (const Eigen::Vector2d& p : positions) c += field.At(p);
  return c;
}

}  // namespace dexplore
