#include "dexplore/world/radio_model.h"

namespace dexplore {

void LineOfSightRadio::Route(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
                             uint8_t* row) const {
  const Eigen::Vector2d& from = positions[static_cast<size_t>(sender)];
  for (size_t j = 0; j < positions.size(); ++j)
    row[j] = static_cast<int>(j) != sender && CanTalk(truth, from, positions[j], params_);
}

CopyFate LineOfSightRadio::Fate(const OccupancyGrid&, const std::vector<Eigen::Vector2d>&, int, int, RadioKind,
                                LinkState&, Rng& rng) const {
  CopyFate fate;
  fate.lost = params_.loss > 0.0 && rng.Uniform() < params_.loss;  // no draw without loss
  fate.delay_s = params_.delay_s;
  return fate;
}

IndoorWifiRadio::IndoorWifiRadio(const RadioParams& params, bool global_plans, bool global_maps)
    : params_(params), global_plans_(global_plans), global_maps_(global_maps) {
  ValidateFields(params_, "radio");
}

void IndoorWifiRadio::Route(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
                            uint8_t* row) const {
  const Eigen::Vector2d& from = positions[static_cast<size_t>(sender)];
  for (size_t j = 0; j < positions.size(); ++j)
    row[j] = static_cast<int>(j) != sender && WifiLinkBudget(truth, from, positions[j], params_).routed;
}

CopyFate IndoorWifiRadio::Fate(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
                               int receiver, RadioKind kind, LinkState& link, Rng& rng) const {
  CopyFate fate;
  fate.delay_s = params_.delay_s;
  if (Global(kind)) {  // in range or not: the link budget does not apply
    fate.lost = params_.loss > 0.0 && rng.Uniform() < params_.loss;
    return fate;
  }
  const Eigen::Vector2d& from = positions[static_cast<size_t>(sender)];
  const Eigen::Vector2d& to = positions[static_cast<size_t>(receiver)];
  if (link.budget_truth != &truth || link.budget_from != from || link.budget_to != to) {
    link.budget_truth = &truth;
    link.budget_from = from;
    link.budget_to = to;
    link.budget_loss = WifiLinkBudget(truth, from, to, params_).loss;
  }
  const double burst_loss = link.bad ? params_.wifi_burst_loss : 0.0;
  const double delivered = (1.0 - link.budget_loss) * (1.0 - params_.loss) * (1.0 - burst_loss);
  fate.lost = rng.Uniform() >= delivered;
  if (bursts()) {
    const double u = rng.Uniform();
    link.bad = link.bad ? !(u < params_.wifi_burst_end) : u < params_.wifi_burst_start;
  }
  return fate;
}

std::shared_ptr<const Radio> MakeRadio(const RadioParams& params, bool global_plans, bool global_maps) {
  ValidateFields(params, "radio");
  if (params.wifi()) return std::make_shared<IndoorWifiRadio>(params, global_plans, global_maps);
  return std::make_shared<LineOfSightRadio>(params, global_plans, global_maps);
}

}  // namespace dexplore
