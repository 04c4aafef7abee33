#pragma once
/// @file comms_factory.h
/// The comms layer of each method (how its plans travel and are stored).

#include <memory>
#include <string>

#include "dexplore/planners/method_params.h"
#include "dexplore/world/comms.h"

namespace dexplore {

/// The comms layer for `method`, or null for methods that exchange no plans.
std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const MethodParams& params, int num_robots,
                                      uint64_t seed);

}  // namespace dexplore
