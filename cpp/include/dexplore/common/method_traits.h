#pragma once
/// @file method_traits.h
/// TEMPORARY (replaced by the layering branch's traits table at merge).

#include <stdexcept>
#include <string>

namespace dexplore {

struct MethodTraits {
  bool shares_plans = false;
  bool latest_per_source = false;
  bool multihop = false;
  bool global_plans = false;
  bool global_maps = false;
};

inline MethodTraits TraitsOf(const std::string& method) {
  MethodTraits c;
  if (method == "mcts" || method == "rrt" || method == "mmpf" || method == "frontier") return c;
  c.shares_plans = true;
  if (method == "dmce") return c;
  if (method == "dmce-global" || method == "dmce-global-plans") {
    c.global_plans = true;
    c.global_maps = method == "dmce-global";
    return c;
  }
  c.latest_per_source = true;
  if (method == "dmce+ppi") return c;
  c.multihop = true;
  if (method == "dmce+mh" || method == "dmce+ppi+mh") return c;
  throw std::invalid_argument("unknown method '" + method + "'");
}

}  // namespace dexplore
