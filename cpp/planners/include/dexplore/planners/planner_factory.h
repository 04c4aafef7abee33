#pragma once
/// @file planner_factory.h
/// Methods by name (docs/design.md section 2 table).

#include <memory>
#include <string>
#include <vector>

#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner.h"

namespace dexplore {

/// Every method name accepted by MakePlanner, sorted.
std::vector<std::string> MethodNames();

/// A planner for one robot. @throws std::invalid_argument for an unknown
/// method (the message lists the known ones) or invalid parameters.
std::unique_ptr<Planner> MakePlanner(const std::string& method, const MethodParams& params,
                                     const RobotParams& robot, int robot_id);

}  // namespace dexplore
