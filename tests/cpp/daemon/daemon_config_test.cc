// dexplored's keys come from the parameter structs' member lists: every listed
// field is a "<group>.<name>" key that sets that very member.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "dexplore/daemon/daemon_config.h"

namespace dexplore {
namespace {

template <class S>
void ExpectGroupKeys(const std::string& group, S& (*get)(DaemonConfig&), std::vector<std::string>* listed) {
  const std::vector<std::string> keys = DaemonConfig::Keys();
  S::Fields([&](const char* name, auto member, const char*, const char*, const Check& check) {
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
      std::string changed = "one-hop";
      for (const std::string& choice : check.choices())
        if (choice != get(direct).*member) changed = choice;
      get(direct).*member = changed;
      by_key.Set(key, changed);
    } else {
      // A changed value the field's rule accepts (keys are checked when set).
      const T base = get(direct).*member;
      T changed = base;
      for (const double candidate : {base + 1.0, base * 0.5, base + 0.01, base - 1.0, 1.0})
        if (static_cast<T>(candidate) != base && check.Accepts(static_cast<T>(candidate))) {
          changed = static_cast<T>(candidate);
          break;
        }
      ASSERT_NE(changed, base) << key << ": no accepted value to set";
      get(direct).*member = changed;
      by_key.Set(key, std::to_string(changed));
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
  ExpectGroupKeys<GoalIntentParams>("gi", [](C c) -> GoalIntentParams& { return c.method_params.gi; }, &listed);
  ExpectGroupKeys<GossipParams>("gossip", [](C c) -> GossipParams& { return c.method_params.gossip; }, &listed);
  ExpectGroupKeys<RrtParams>("rrt", [](C c) -> RrtParams& { return c.method_params.rrt; }, &listed);
  ExpectGroupKeys<MmpfParams>("mmpf", [](C c) -> MmpfParams& { return c.method_params.mmpf; }, &listed);
  ExpectGroupKeys<MarvelParams>("marvel", [](C c) -> MarvelParams& { return c.method_params.marvel; }, &listed);
  // Every dotted key other than map.* and the test hooks (test.*, below) is one of the listed fields.
  for (const std::string& key : DaemonConfig::Keys()) {
    if (key.find('.') == std::string::npos || key.rfind("map.", 0) == 0 || key.rfind("test.", 0) == 0) continue;
    EXPECT_NE(std::find(listed.begin(), listed.end(), key), listed.end()) << key << " is not in a member list";
  }
}

TEST(DaemonConfig, TheTestHooksAreOffByDefaultAndSetTheirMembers) {
  DaemonConfig c;
  EXPECT_EQ(c.test_throw_at_decision, 0);
  c.Set("test.throw_at_decision", "4");
  EXPECT_EQ(c.test_throw_at_decision, 4);
  c.num_robots = 1;
  c.map.width = c.map.height = 10;
  c.Validate();
  c.test_throw_at_decision = -1;
  try {
    c.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test.throw_at_decision"), std::string::npos) << e.what();
  }
  const std::vector<std::string> keys = DaemonConfig::Keys();
  EXPECT_TRUE(std::binary_search(keys.begin(), keys.end(), "test.throw_at_decision"));
}

TEST(DaemonConfig, SetAndValidateNameTheKeyOfAListedField) {
  DaemonConfig c;
  c.map.width = c.map.height = 10;
  EXPECT_NO_THROW(c.Validate());
  try {  // a key is checked against its field's rule when it is set
    c.Set("agent.tile_cells", "300");
    ADD_FAILURE() << "agent.tile_cells = 300 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("agent.tile_cells must be in [4, 200]"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.agent.tile_cells, AgentParams().tile_cells);
  c.robot.lidar.range_m = 0;  // and a member set directly, by Validate
  try {
    c.Validate();
    ADD_FAILURE() << "lidar.range_m = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lidar.range_m"), std::string::npos) << e.what();
  }
}

TEST(DaemonConfig, RobotIoHasItsOwnHostLocalLcmUrl) {
  DaemonConfig c;
  c.map.width = c.map.height = 10;
  EXPECT_EQ(c.robot_lcm_url, "udpm://239.255.76.68:7668?ttl=0");
  EXPECT_NE(c.robot_lcm_url, c.lcm_url);
  c.Set("lcm_url", "udpm://239.255.76.67:7667?ttl=1");
  c.Set("robot_lcm_url", "udpm://239.255.76.67:7667?ttl=0");  // the same group and port: the same bus
  try {
    c.Validate();
    ADD_FAILURE() << "robot I/O on the radio's URL accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot_lcm_url must be set and name another bus"), std::string::npos)
        << e.what();
  }
  c.Set("robot_lcm_url", "");
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c.Set("lcm_url", "");  // LCM's default, udpm://239.255.76.67:7667?ttl=0 unless $LCM_DEFAULT_URL says otherwise
  c.Set("robot_lcm_url", "udpm://239.255.76.67:7667?ttl=0");
  if (std::getenv("LCM_DEFAULT_URL") == nullptr) {
    EXPECT_THROW(c.Validate(), std::invalid_argument);
  }
  c.Set("robot_lcm_url", "udpm://239.255.76.67:7668?ttl=0");
  EXPECT_NO_THROW(c.Validate());
}

TEST(DaemonConfig, ReadsARunConfigDumpWithTheWorldsGroupsLeftOut) {
  DaemonConfig c;
  c.Table().FromText("env = \"forest\"\nrobots = 4\nmethod = \"dmce\"\nseed = 7\nduration_s = 450.0\n"
                     "start = [1.0, 2.0]\n[episode]\ndt_s = 0.1\n[radio]\nrange_m = 30.0\n"
                     "[mcts]\ngamma = 0.75\n",
                     "run.toml");
  EXPECT_EQ(c.num_robots, 4);
  EXPECT_EQ(c.method, "dmce");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.method_params.mcts.gamma, 0.75);
  EXPECT_THROW(c.Table().FromText("[map]\nwidht = 3\n", "robot.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
