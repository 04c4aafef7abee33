#pragma once
/// @file gossip_params.h
/// Parameters of plan exchange between robots (DMCE family).

#include <cstdlib>
#include <string>

#include "dexplore/common/param_list.h"

namespace dexplore {

/// Reads a relay policy spec: a built-in name, optionally with its argument
/// ("hop-limited:3" relays, "byte-budget:1500" bytes/s, "adaptive-gossip:8"
/// relayers), which then replaces the matching default. False for an unknown
/// name or a bad argument (outputs untouched).
inline bool ParseRelayPolicySpec(const std::string& spec, std::string* name, int* hop_limit, double* bytes_per_s,
                                 double* relayers) {
  const size_t colon = spec.find(':');
  const std::string n = spec.substr(0, colon);
  if (n != "one-hop" && n != "flood-latest" && n != "hop-limited" && n != "byte-budget" && n != "adaptive-gossip")
    return false;
  if (colon != std::string::npos) {
    const std::string arg = spec.substr(colon + 1);
    char* end = nullptr;
    if (arg.empty()) return false;
    if (n == "hop-limited") {
      const long k = std::strtol(arg.c_str(), &end, 10);
      if (*end != '\0' || k < 0 || k > 1000000) return false;
      *hop_limit = static_cast<int>(k);
    } else if (n == "byte-budget" || n == "adaptive-gossip") {
      const double v = std::strtod(arg.c_str(), &end);
      if (*end != '\0' || !(v >= 0.0) || v > 1e12 || (n == "adaptive-gossip" && !(v > 0.0))) return false;
      *(n == "byte-budget" ? bytes_per_s : relayers) = v;
    } else {
      return false;  // one-hop and flood-latest take no argument
    }
  }
  *name = n;
  return true;
}

/// How plans are published, validated, stored and relayed.
struct GossipParams {
  double publish_period_s = 0.5;  ///< every robot publishes its plan this often (2 Hz), seconds
  int buffer_per_peer = 10;       ///< DMCE: plans kept per peer (last N received, no expiry)
  double fresh_s = 5.0;           ///< PPI/MH stores: plans older than this (T_c) are dropped, seconds
  /// Relay policy: "" = the method's default (one-hop; adaptive-gossip for the
  /// +mh methods), or "one-hop", "flood-latest", "hop-limited", "byte-budget",
  /// "adaptive-gossip", optionally with its argument (ParseRelayPolicySpec).
  std::string relay_policy;
  int hop_limit = 2;              ///< hop-limited: relay plans that have made fewer than this many hops
  double bytes_per_s = 2000.0;    ///< byte-budget: bytes each robot may broadcast per second
  /// adaptive-gossip: expected relays of a plan per neighbourhood. 12: the same as
  /// flood-latest wherever no robot hears more than 12 others (every team of up to 13).
  double relayers = 12.0;
  int max_waypoints = 64;         ///< decoder: more waypoints than this is rejected
  int max_hop_count = 64;         ///< decoder: a larger hop count is rejected
  /// Seal every robot-to-robot message (plans, map tiles, beacons) with an
  /// HMAC-SHA256 of the team key and reject what is not authentic or is
  /// replayed (gossip/auth.h). Tags count in the payload.
  bool authenticate = false;
  /// The team key file (dexplore keygen); "" with authenticate: the fixed,
  /// public simulation key (measures the cost, keeps no secret).
  std::string key_file;
  /// authenticate: a sender's sequence may run ahead of the last one accepted by
  /// at most auth_max_burst + auth_max_rate_hz x the seconds since (gossip/auth.h).
  double auth_max_rate_hz = 5000.0;
  int auth_max_burst = 100000;
  /// The member list (common/param_list.h); config group "gossip".
  template <class V>
  static void Fields(V&& v) {
    v("publish_period_s", &GossipParams::publish_period_s, "seconds", "plan publish period", Positive());
    v("buffer_per_peer", &GossipParams::buffer_per_peer, "count", "dmce: plans kept per peer", InRange(1, 10000));
    v("fresh_s", &GossipParams::fresh_s, "seconds", "ppi/mh stores drop plans older than this (T_c)", AtLeast(0));
    v("relay_policy", &GossipParams::relay_policy, "",
      "\"\" (method default), one-hop, flood-latest, hop-limited[:K], byte-budget[:BYTES_PER_S] or "
      "adaptive-gossip[:RELAYERS] (an argument replaces hop_limit, bytes_per_s or relayers)",
      CustomText(
          [](const std::string& spec) {
            std::string name;
            int k = 0;
            double b = 0, r = 1;
            return spec.empty() || ParseRelayPolicySpec(spec, &name, &k, &b, &r);
          },
          "\"\" (method default), one-hop, flood-latest, hop-limited[:K], byte-budget[:BYTES_PER_S] or "
          "adaptive-gossip[:RELAYERS]"));
    v("hop_limit", &GossipParams::hop_limit, "count", "hop-limited: at most this many relays", AtLeast(0));
    v("bytes_per_s", &GossipParams::bytes_per_s, "bytes/s", "byte-budget: broadcast budget per robot", AtLeast(0));
    v("relayers", &GossipParams::relayers, "count",
      "adaptive-gossip: expected relays of a plan per neighbourhood (each robot relays with p = relayers / neighbours)",
      Positive());
    v("max_waypoints", &GossipParams::max_waypoints, "count", "decoder rejects longer plans", InRange(1, 100000));
    v("max_hop_count", &GossipParams::max_hop_count, "count", "decoder rejects larger hop counts", AtLeast(0));
    v("authenticate", &GossipParams::authenticate, "bool",
      "seal robot-to-robot messages with HMAC-SHA256 of the team key; reject forged and replayed ones", Any());
    v("key_file", &GossipParams::key_file, "", "team key file (dexplore keygen); \"\": the public simulation key",
      Any());
    v("auth_max_rate_hz", &GossipParams::auth_max_rate_hz, "1/s",
      "authenticate: a sender's sequence may run ahead at most this fast (plus auth_max_burst)", Positive());
    v("auth_max_burst", &GossipParams::auth_max_burst, "count",
      "authenticate: how far a sender's sequence may run ahead at once", AtLeast(0));
  }
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const { ValidateFields(*this, "gossip"); }
};

}  // namespace dexplore
