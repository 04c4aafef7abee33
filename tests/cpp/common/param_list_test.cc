// The member list of a parameter struct (common/param_list.h): checks, their
// text, and ValidateFields naming "<group>.<name>".
#include "dexplore/common/param_list.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dexplore/common/gossip_params.h"
#include "dexplore/common/robot_params.h"

namespace dexplore {
namespace {

struct Toy {
  double rate_hz = 2.0;
  int count = 3;
  std::string mode = "a";
  bool flag = false;
  template <class V>
  static void Fields(V&& v) {
    v("rate_hz", &Toy::rate_hz, "Hz", "how often", Positive());
    v("count", &Toy::count, "count", "how many", InRange(1, 8).Because("8 fit in a byte"));
    v("mode", &Toy::mode, "", "which", OneOf({"a", "b"}, "a or b"));
    v("flag", &Toy::flag, "bool", "whether", Any());
  }
};

std::string Error(const Toy& t) {
  try {
    ValidateFields(t, "toy");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParamList, DescribesChecks) {
  EXPECT_EQ(Positive().Describe(), "positive");
  EXPECT_EQ(AtLeast(0).Describe(), ">= 0");
  EXPECT_EQ(InRange(1, 100000).Describe(), "in [1, 100000]");
  EXPECT_EQ(InRange(0, 1, "(]").Describe(), "in (0, 1]");
  EXPECT_EQ(InRange(0, 180, "[)").Describe(), "in [0, 180)");
  EXPECT_EQ(InRange(0.01, 5).Describe(), "in [0.01, 5]");
  EXPECT_EQ(Finite().Describe(), "finite");
  EXPECT_EQ(Any().Describe(), "");
}

TEST(ParamList, IntervalsAreFiniteAndRespectTheirBrackets) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Positive().Accepts(0.0));
  EXPECT_FALSE(Positive().Accepts(inf));
  EXPECT_FALSE(AtLeast(0).Accepts(nan));
  EXPECT_TRUE(AtLeast(0).Accepts(0.0));
  EXPECT_FALSE(InRange(0, 1, "(]").Accepts(0.0));
  EXPECT_TRUE(InRange(0, 1, "(]").Accepts(1.0));
  EXPECT_FALSE(InRange(0, 180, "[)").Accepts(180.0));
  EXPECT_TRUE(InRange(1, 8).Accepts(8));
  EXPECT_FALSE(InRange(1, 8).Accepts(9));
  EXPECT_FALSE(Finite().Accepts(inf));
  EXPECT_TRUE(Any().Accepts(nan));
  EXPECT_TRUE(Custom([](double v) { return v == 0.0 || v > 2.0; }, "0 or > 2").Accepts(3.0));
  EXPECT_FALSE(Custom([](double v) { return v == 0.0 || v > 2.0; }, "0 or > 2").Accepts(1.0));
}

TEST(ParamList, ValidateFieldsNamesGroupRuleUnitAndValue) {
  Toy t;
  EXPECT_EQ(Error(t), "");
  t.rate_hz = -0.5;
  EXPECT_EQ(Error(t), "toy.rate_hz must be positive (Hz), got -0.5");
  t = Toy();
  t.count = 9;
  EXPECT_EQ(Error(t), "toy.count must be in [1, 8], got 9 (8 fit in a byte)");
  t = Toy();
  t.mode = "c";
  EXPECT_EQ(Error(t), "toy.mode must be one of a or b, got 'c'");
}

TEST(ParamList, ListsEveryFieldOnceInOrder) {
  std::vector<std::string> names;
  Toy::Fields([&](const char* name, auto, const char*, const char*, const Check&) { names.push_back(name); });
  EXPECT_EQ(names, (std::vector<std::string>{"rate_hz", "count", "mode", "flag"}));
}

TEST(ParamList, SharedStructsValidateThroughTheirLists) {
  GossipParams g;
  EXPECT_NO_THROW(g.Validate());
  g.relay_policy = "carrier-pigeon";
  try {
    g.Validate();
    ADD_FAILURE() << "unknown relay policy accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gossip.relay_policy must be \"\" (method default), one-hop"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'carrier-pigeon'"), std::string::npos) << e.what();
  }
  RobotParams r;
  EXPECT_NO_THROW(r.Validate());
  r.lidar.beams = 0;
  try {
    r.Validate();
    ADD_FAILURE() << "0 beams accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "lidar.beams must be in [1, 100000], got 0");
  }
}

}  // namespace
}  // namespace dexplore
