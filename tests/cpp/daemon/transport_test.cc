#include "dexplore/daemon/transport.h"

#include <gtest/gtest.h>

namespace dexplore {
namespace {

TEST(UdpDrops, SumsTheDropsColumnOfOurSockets) {
  const std::string table =
      "   sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  timeout inode ref "
      "pointer drops\n"
      " 9183: 00000000:CEB4 00000000:0000 07 00000000:00000000 00:00000000 00000000     0        0 577309 2 "
      "00000000786965fc 0\n"
      "13086: 434CFFEF:1DF3 00000000:0000 07 00000000:00000000 00:00000000 00000000     0        0 577310 2 "
      "000000003e291b13 1605\n"
      "13087: 434CFFEF:1DF3 00000000:0000 07 00000000:00000000 00:00000000 00000000     0        0 999999 2 "
      "000000003e291b13 7\n";
  EXPECT_EQ(UdpDropsOf(table, {577309, 577310}), 1605);
  EXPECT_EQ(UdpDropsOf(table, {999999}), 7);
  EXPECT_EQ(UdpDropsOf(table, {1}), -1);
  EXPECT_EQ(UdpDropsOf("garbage\nnot a table\n", {577310}), -1);
  EXPECT_GE(UdpDropsOfThisProcess(), -1);
}

}  // namespace
}  // namespace dexplore
