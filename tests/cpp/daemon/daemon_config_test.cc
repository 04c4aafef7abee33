// dexplored's keys come from the parameter structs' member lists: every listed
// field is a "<group>.<name>" key that sets that very member.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "dexplore/daemon/daemon_config.h"

namespace dexplore {
namespace {

template <class S>
void ExpectGroupKeys(const std::string& group, S& (*get)(DaemonConfig&), std::vector<std::string>* listed) {
  const std::vector<std::string> keys = DaemonConfig::Keys();
  S::Fields([&](const char* name, auto member, const char*, const char*, const Check&) {
    const std::string key = group + "." + name;
    listed->push_back(key);
    EXPECT_TRUE(std::binary_search(keys.begin(), keys.end(), key)) << key << " is not a dexplored key";
    // Setting the key writes the member: compare the dump of a config set through the key
    // with one whose member was set directly to the default's text.
    DaemonConfig by_key;
    DaemonConfig direct;
    using T = std::remove_reference_t<decltype(get(direct).*member)>;
    if constexpr (std::is_same_v<T, bool>) {
      get(direct).*member = !(get(direct).*member);
      by_key.Set(key, get(direct).*member ? "true" : "false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      get(direct).*member = "one-hop";
      by_key.Set(key, "one-hop");
    } else {
      get(direct).*member = static_cast<T>(get(direct).*member + 1);
      by_key.Set(key, std::to_string(get(direct).*member));
    }
    EXPECT_EQ(by_key.Dump(), direct.Dump()) << key;
  });
}

TEST(DaemonConfig, EveryListedFieldIsAKeyThatSetsItsMember) {
  std::vector<std::string> listed;
  using C = DaemonConfig&;
  ExpectGroupKeys<RobotParams>("robot", [](C c) -> RobotParams& { return c.robot; }, &listed);
  ExpectGroupKeys<LidarParams>("lidar", [](C c) -> LidarParams& { return c.robot.lidar; }, &listed);
  ExpectGroupKeys<AgentParams>("agent", [](C c) -> AgentParams& { return c.agent; }, &listed);
  ExpectGroupKeys<FrontierParams>("frontier", [](C c) -> FrontierParams& { return c.method_params.frontier; },
                                  &listed);
  ExpectGroupKeys<MctsParams>("mcts", [](C c) -> MctsParams& { return c.method_params.mcts; }, &listed);
  ExpectGroupKeys<PpiParams>("ppi", [](C c) -> PpiParams& { return c.method_params.ppi; }, &listed);
  ExpectGroupKeys<GossipParams>("gossip", [](C c) -> GossipParams& { return c.method_params.gossip; }, &listed);
  ExpectGroupKeys<RrtParams>("rrt", [](C c) -> RrtParams& { return c.method_params.rrt; }, &listed);
  ExpectGroupKeys<MmpfParams>("mmpf", [](C c) -> MmpfParams& { return c.method_params.mmpf; }, &listed);
  ExpectGroupKeys<MarvelParams>("marvel", [](C c) -> MarvelParams& { return c.method_params.marvel; }, &listed);
  // Every dotted key other than map.* is one of the listed fields.
  for (const std::string& key : DaemonConfig::Keys()) {
    if (key.find('.') == std::string::npos || key.rfind("map.", 0) == 0) continue;
    EXPECT_NE(std::find(listed.begin(), listed.end(), key), listed.end()) << key << " is not in a member list";
  }
}

TEST(DaemonConfig, ValidateNamesTheKeyOfAListedField) {
  DaemonConfig c;
  c.map.width = c.map.height = 10;
  EXPECT_NO_THROW(c.Validate());
  c.Set("agent.tile_cells", "300");
  try {
    c.Validate();
    ADD_FAILURE() << "agent.tile_cells = 300 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("agent.tile_cells must be in [4, 200]"), std::string::npos) << e.what();
  }
  c.Set("agent.tile_cells", "32");
  c.Set("lidar.range_m", "0");
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
