// Relay policy specs (common/gossip_params.h ParseRelayPolicySpec): a name and
// an optional argument, read the same by the config table, MakeRelayPolicy and dexplored.
#include "dexplore/gossip/relay_policy.h"

#include <gtest/gtest.h>

#include <string>

#include "dexplore/common/param_table.h"

namespace dexplore {
namespace {

TEST(RelayPolicySpec, AnArgumentReplacesItsDefault) {
  std::string name;
  int k = 2;
  double bytes = 2000.0, relayers = 12.0;
  ASSERT_TRUE(ParseRelayPolicySpec("hop-limited:3", &name, &k, &bytes, &relayers));
  EXPECT_EQ(name, "hop-limited");
  EXPECT_EQ(k, 3);
  ASSERT_TRUE(ParseRelayPolicySpec("byte-budget:1500", &name, &k, &bytes, &relayers));
  EXPECT_EQ(bytes, 1500.0);
  ASSERT_TRUE(ParseRelayPolicySpec("adaptive-gossip:8", &name, &k, &bytes, &relayers));
  EXPECT_EQ(relayers, 8.0);
  ASSERT_TRUE(ParseRelayPolicySpec("one-hop", &name, &k, &bytes, &relayers));
  EXPECT_EQ(name, "one-hop");
  for (const char* bad : {"", "two-hop", "hop-limited:", "hop-limited:x", "hop-limited:-1", "one-hop:2",
                          "adaptive-gossip:0", "byte-budget:1e999", "flood-latest:1"})
    EXPECT_FALSE(ParseRelayPolicySpec(bad, &name, &k, &bytes, &relayers)) << bad;
  EXPECT_EQ(k, 3);  // a refused spec changes nothing
}

TEST(RelayPolicySpec, TheConfigKeyAndTheFactoryTakeTheSameSpecs) {
  GossipParams g;
  ParamTable table;
  table.AddGroup("gossip", g);
  table.Set("gossip.relay_policy", std::string("hop-limited:3"));
  EXPECT_EQ(g.relay_policy, "hop-limited:3");
  EXPECT_THROW(table.Set("gossip.relay_policy", std::string("hop-limited:x")), std::invalid_argument);
  const auto policy = MakeRelayPolicy("hop-limited:3");
  ASSERT_NE(dynamic_cast<HopLimitedRelay*>(policy.get()), nullptr);
  try {
    MakeRelayPolicy("two-hop");
    ADD_FAILURE() << "two-hop accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hop-limited:K"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dexplore
