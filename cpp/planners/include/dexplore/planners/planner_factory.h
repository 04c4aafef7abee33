#pragma once
/// @file planner_factory.h
/// Planners by method name (docs/design.md section 2 table). The methods and
/// their traits (MethodNames(), TraitsOf()) are in common/method_traits.h.

#include <memory>
#include <string>

#include "dexplore/common/method_traits.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner.h"

namespace dexplore {

/// A planner for one robot, of the kind TraitsOf(method).planner.
/// @throws std::invalid_argument for an unknown method (the message lists the
/// known ones) or invalid parameters.
std::unique_ptr<Planner> MakePlanner(const std::string& method, const MethodParams& params,
                                     const RobotParams& robot, int robot_id);

}  // namespace dexplore
