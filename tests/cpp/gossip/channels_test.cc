#include "dexplore/gossip/channels.h"

#include <gtest/gtest.h>

namespace dexplore {
namespace {

TEST(Channels, NamesAndParsing) {
  ChannelNames c;
  EXPECT_EQ(c.Pose(3), "DX3_POSE");
  EXPECT_EQ(c.Goal(3), "DX3_GOAL");
  EXPECT_EQ(c.GoalResult(3), "DX3_GOAL_RESULT");
  EXPECT_EQ(c.Tx(3, RadioKind::kPlan), "DX3_TX_PLAN");
  EXPECT_EQ(c.Rx(1, 12, RadioKind::kBeacon), "DX1_RX12_BEACON");
  int r = -1, t = -1;
  RadioKind k = RadioKind::kPlan;
  EXPECT_TRUE(c.ParseRx("DX1_RX12_MAP", &r, &t, &k));
  EXPECT_EQ(r, 1);
  EXPECT_EQ(t, 12);
  EXPECT_EQ(k, RadioKind::kMap);
  EXPECT_TRUE(c.ParseTx("DX7_TX_BEACON", &t, &k));
  EXPECT_EQ(t, 7);
  EXPECT_EQ(k, RadioKind::kBeacon);
  for (const char* bad : {"DX1_RX12_MAPS", "DX01_TX_PLAN", "DX1_RX99999999_PLAN", "DX_TX_PLAN", "DXa_TX_PLAN",
                          "DY1_TX_PLAN", "DX1_TX_", "DX1_RX2PLAN", ""}) {
    EXPECT_FALSE(c.ParseRx(bad, &r, &t, &k)) << bad;
    EXPECT_FALSE(c.ParseTx(bad, &t, &k)) << bad;
  }
  EXPECT_LT(c.Rx(999, 999, RadioKind::kBeacon).size(), 64u);
}

TEST(Channels, ParseReadsAnyTeamsChannel) {
  const auto rx = ChannelNames::Parse("ABC12_RX3_PLAN");
  ASSERT_TRUE(rx.has_value());
  EXPECT_EQ(rx->prefix, "ABC");
  EXPECT_EQ(rx->robot, 12);
  EXPECT_EQ(rx->name, "RX_PLAN");
  EXPECT_EQ(rx->transmitter, 3);
  ChannelNames c;
  for (const std::string& name : {c.Pose(0), c.Scan(1), c.LocalMap(2), c.Goal(3), c.GoalResult(4), c.Status(5),
                                  c.Belief(6), c.Tx(7, RadioKind::kMap)}) {
    const auto p = ChannelNames::Parse(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_EQ(p->prefix + std::to_string(p->robot) + "_" + p->name, name);
    EXPECT_EQ(p->transmitter, -1);
  }
  for (const char* bad : {"DX1_RX12_MAPS", "DX01_POSE", "DX_POSE", "1_POSE", "DX1_POSES", "DX1", ""})
    EXPECT_FALSE(ChannelNames::Parse(bad).has_value()) << bad;
  EXPECT_EQ(c.TxPattern(), "DX[0-9]+_TX_(PLAN|MAP|BEACON)");
  EXPECT_EQ(ChannelNames{ChannelNames::kAnyPrefix}.RxPattern(), "[A-Za-z]+[0-9]+_RX[0-9]+_(PLAN|MAP|BEACON)");
}

}  // namespace
}  // namespace dexplore
