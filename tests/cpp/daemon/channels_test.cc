#include "dexplore/daemon/channels.h"

#include <gtest/gtest.h>

namespace dexplore {
namespace {

TEST(Channels, NamesAndParsing) {
  ChannelNames c;
  EXPECT_EQ(c.Pose(3), "DX3_POSE");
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

}  // namespace
}  // namespace dexplore
