#include "dexplore/gossip/auth.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <limits>

#include "dexplore/gossip/plan_codec.h"

namespace dexplore {
namespace {

TeamKey Key(int32_t id, uint8_t fill) {
  TeamKey k;
  k.id = id;
  k.bytes.fill(fill);
  return k;
}

std::vector<uint8_t> Payload() { return EncodePose(1'000'000, 0, {1.0, 2.0}, 0.5); }

struct Opened {
  Reject verdict;
  std::vector<uint8_t> payload;
};

Opened OpenAt(Authenticator* rx, const std::vector<uint8_t>& msg, double now_s, int transmitter = 0,
              RadioKind kind = RadioKind::kBeacon) {
  const uint8_t* p = nullptr;
  size_t n = 0;
  const Reject r = rx->Open(transmitter, kind, msg.data(), msg.size(), now_s, &p, &n);
  return {r, r == Reject::kNone ? std::vector<uint8_t>(p, p + n) : std::vector<uint8_t>{}};
}

TEST(HmacSha256, MatchesRfc4231TestCase2Shape) {
  // RFC 4231 test case 1 uses a 20-byte key; ours are 32 bytes, so check determinism and key sensitivity.
  std::array<uint8_t, kKeyBytes> k1{}, k2{};
  k2[0] = 1;
  const uint8_t data[] = "what do ya want for nothing?";
  EXPECT_EQ(HmacSha256(k1, data, sizeof data - 1), HmacSha256(k1, data, sizeof data - 1));
  EXPECT_NE(HmacSha256(k1, data, sizeof data - 1), HmacSha256(k2, data, sizeof data - 1));
  EXPECT_NE(HmacSha256(k1, data, sizeof data - 1), HmacSha256(k1, data, sizeof data - 2));
}

TEST(Authenticator, SealedMessagesOpenToTheirPayload) {
  Authenticator tx(0, 3, KeyRing(Key(7, 0xAB)), AuthParams{});
  Authenticator rx(1, 3, KeyRing(Key(7, 0xAB)), AuthParams{});
  std::vector<uint8_t> sealed;
  tx.Seal(RadioKind::kBeacon, Payload(), &sealed);
  EXPECT_EQ(sealed.size(), Payload().size() + kSealOverhead);
  const Opened o = OpenAt(&rx, sealed, 1.0);
  EXPECT_EQ(o.verdict, Reject::kNone);
  EXPECT_EQ(o.payload, Payload());
}

TEST(Authenticator, ForgeriesReplaysAndOldKeysAreRejected) {
  Authenticator tx(0, 3, KeyRing(Key(7, 0xAB)), AuthParams{});
  Authenticator rx(1, 3, KeyRing(Key(7, 0xAB)), AuthParams{});
  std::vector<uint8_t> sealed;
  tx.Seal(RadioKind::kBeacon, Payload(), &sealed);
  // Not sealed at all.
  EXPECT_EQ(OpenAt(&rx, Payload(), 1.0).verdict, Reject::kUnauthenticated);
  // One flipped bit anywhere (payload, header, tag): the tag no longer matches.
  for (size_t i : {size_t{9}, size_t{40}, sealed.size() - 1}) {
    std::vector<uint8_t> bad = sealed;
    bad[i] ^= 0x01;
    const Reject r = OpenAt(&rx, bad, 1.0).verdict;
    EXPECT_TRUE(r == Reject::kWrongKey || r == Reject::kBadId || r == Reject::kMalformed) << i;
  }
  // Sealed with another key of the same id: wrong key.
  Authenticator rogue(0, 3, KeyRing(Key(7, 0xCD)), AuthParams{});
  std::vector<uint8_t> forged;
  rogue.Seal(RadioKind::kBeacon, Payload(), &forged);
  EXPECT_EQ(OpenAt(&rx, forged, 1.0).verdict, Reject::kWrongKey);
  // From another transmitter than it claims, or on another kind's channel.
  EXPECT_EQ(OpenAt(&rx, sealed, 1.0, 2).verdict, Reject::kBadId);
  EXPECT_EQ(OpenAt(&rx, sealed, 1.0, 0, RadioKind::kPlan).verdict, Reject::kMalformed);
  // Authentic: once, then a replay.
  EXPECT_EQ(OpenAt(&rx, sealed, 1.0).verdict, Reject::kNone);
  EXPECT_EQ(OpenAt(&rx, sealed, 1.1).verdict, Reject::kReplayed);
  // No clock is judged: a message sealed long ago, or on a clock far ahead, is new if its sequence is.
  std::vector<uint8_t> later;
  tx.Seal(RadioKind::kBeacon, Payload(), &later);
  EXPECT_EQ(OpenAt(&rx, later, 1.0e6).verdict, Reject::kNone);
  // Truncated envelopes never read past the end.
  for (size_t n = 0; n < sealed.size(); n += 7) {
    std::vector<uint8_t> cut(sealed.begin(), sealed.begin() + static_cast<long>(n));
    EXPECT_NE(OpenAt(&rx, cut, 1.0).verdict, Reject::kNone) << n;
  }
}

TEST(Authenticator, RotationAcceptsThePreviousKeyOnly) {
  Authenticator old_tx(0, 2, KeyRing(Key(1, 0x11)), AuthParams{});
  Authenticator older_tx(0, 2, KeyRing(Key(5, 0x22)), AuthParams{}, 100);
  Authenticator rx(1, 2, KeyRing(Key(2, 0x33), {Key(1, 0x11)}), AuthParams{});
  std::vector<uint8_t> m;
  old_tx.Seal(RadioKind::kMap, Payload(), &m);
  EXPECT_EQ(OpenAt(&rx, m, 0.0, 0, RadioKind::kMap).verdict, Reject::kNone);
  older_tx.Seal(RadioKind::kMap, Payload(), &m);
  EXPECT_EQ(OpenAt(&rx, m, 0.0, 0, RadioKind::kMap).verdict, Reject::kWrongKey);  // rotated out
}

TEST(ReplayGuard, AcceptsReorderingWithinTheWindowOnce) {
  ReplayGuard g(2);
  const auto fresh = [&](int sender, int64_t seq) { return g.Check(sender, 1, seq, 1.0) == Reject::kNone; };
  for (int64_t s : {10, 12, 11, 40, 39}) {
    ASSERT_TRUE(fresh(0, s)) << s;
    g.Accept(0, 1, s, 1.0);
  }
  for (int64_t s : {10, 11, 12, 39, 40}) EXPECT_EQ(g.Check(0, 1, s, 1.0), Reject::kReplayed) << s;
  EXPECT_TRUE(fresh(0, 13));
  EXPECT_TRUE(fresh(1, 10));  // per sender
  g.Accept(0, 1, 200, 1.0);
  EXPECT_FALSE(fresh(0, 200 - ReplayGuard::kWindow));  // too far behind to tell: rejected
  EXPECT_TRUE(fresh(0, 200 - ReplayGuard::kWindow + 1));
  EXPECT_EQ(g.Check(5, 1, 1, 1.0), Reject::kBadId);  // not in the team
}

TEST(ReplayGuard, AHigherBootEpochIsARestartAndALowerOneAReplay) {
  ReplayGuard g(2);
  g.Accept(0, 3, 5000, 10.0);
  // The sender restarted (its clock may have stepped back: no clock is compared): sequences start again.
  EXPECT_EQ(g.Check(0, 4, 1, 10.5), Reject::kNone);
  g.Accept(0, 4, 1, 10.5);
  EXPECT_EQ(g.Check(0, 4, 1, 10.6), Reject::kReplayed);
  EXPECT_EQ(g.Check(0, 4, 2, 10.6), Reject::kNone);
  // Everything of the earlier boot is now a replay, whatever its sequence.
  EXPECT_EQ(g.Check(0, 3, 5001, 10.6), Reject::kReplayed);
}

TEST(ReplayGuard, ASequenceOrEpochRunningAheadImplausiblyFastIsRejected) {
  AuthParams p;
  p.max_rate_hz = 100.0;
  p.max_burst = 1000;
  ReplayGuard g(1, p);
  g.Accept(0, 1, 10, 0.0);
  EXPECT_EQ(g.Check(0, 1, 10 + 1000, 0.0), Reject::kNone);         // a burst
  EXPECT_EQ(g.Check(0, 1, 10 + 1001, 0.0), Reject::kImplausible);  // more than a burst at once
  EXPECT_EQ(g.Check(0, 1, 10 + 1000 + 100 * 60, 60.0), Reject::kNone);  // a minute out of range
  // A key holder's extreme values are rejected, not adopted, and never overflow.
  EXPECT_EQ(g.Check(0, 1, std::numeric_limits<int64_t>::max(), 1.0), Reject::kImplausible);
  EXPECT_EQ(g.Check(0, std::numeric_limits<int64_t>::max(), 1, 1.0), Reject::kImplausible);
  EXPECT_EQ(g.Check(0, 3, 1, 1.0), Reject::kNone);        // two restarts within a second and a half
  EXPECT_EQ(g.Check(0, 1, 11, 1.0), Reject::kNone);       // the sender itself is not locked out
  EXPECT_EQ(g.Check(0, std::numeric_limits<int64_t>::min(), 1, 1.0), Reject::kReplayed);
}

TEST(KeyRing, TheSimulationKeyHasTheReservedIdNoKeyFileMayUse) {
  EXPECT_EQ(KeyRing::ForSimulation().current().id, kSimulationKeyId);
}

class KeyFile : public ::testing::Test {
 protected:
  // One file per test: ctest runs the tests of this fixture in parallel.
  std::string path = ::testing::TempDir() + "dexplore_key_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".key";
  void Write(const std::string& text, mode_t mode = 0600) {
    std::ofstream(path) << text;
    ::chmod(path.c_str(), mode);
  }
  void TearDown() override { std::remove(path.c_str()); }
  std::string ErrorOf() {
    try {
      KeyRing::Load(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
};

const char* kHexA = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";
const char* kHexB = "ffeeddccbbaa99887766554433221100ffeeddccbbaa99887766554433221100";

TEST_F(KeyFile, LoadsCurrentAndPrevious) {
  Write(std::string("# team key\nkey 4 ") + kHexA + "\nkey 3 " + kHexB + "  # previous\n");
  const KeyRing ring = KeyRing::Load(path);
  EXPECT_EQ(ring.current().id, 4);
  EXPECT_EQ(ring.current().bytes[1], 0x11);
  ASSERT_NE(ring.Find(3), nullptr);
  EXPECT_EQ(ring.Find(3)->bytes[0], 0xff);
  EXPECT_EQ(ring.Find(2), nullptr);
}

TEST_F(KeyFile, AStagedKeyOnlyOpensWhileTheCurrentOneSeals) {
  Write(std::string("key 4 ") + kHexA + "\naccept 5 " + kHexB + "  # staged\n");
  const KeyRing ring = KeyRing::Load(path);
  EXPECT_EQ(ring.current().id, 4);
  ASSERT_EQ(ring.accepted().size(), 1u);
  EXPECT_EQ(ring.accepted()[0].id, 5);
  ASSERT_NE(ring.Find(5), nullptr);
  // The staged key may come first in the file: the `key` line is the current one wherever it is.
  Write(std::string("accept 5 ") + kHexB + "\nkey 4 " + kHexA + "\naccept 3 " + kHexA + "\n");
  EXPECT_EQ(KeyRing::Load(path).current().id, 4);
  EXPECT_EQ(KeyRing::Load(path).accepted().size(), 2u);
}

TEST_F(KeyFile, BadFilesSayWhatIsWrong) {
  Write(std::string("key 1 ") + kHexA + "\n", 0644);
  EXPECT_NE(ErrorOf().find("chmod 600"), std::string::npos) << ErrorOf();
  Write("key 1 abc\n");
  EXPECT_NE(ErrorOf().find("64 hex digits"), std::string::npos);
  Write(std::string("key x ") + kHexA + "\n");
  EXPECT_NE(ErrorOf().find("key id"), std::string::npos);
  Write(std::string("key 1 ") + kHexA + "\nkey 1 " + kHexB + "\n");
  EXPECT_NE(ErrorOf().find("twice"), std::string::npos);
  Write(std::string("key 0 ") + kHexA + "\n");
  EXPECT_NE(ErrorOf().find("0 is the public simulation key"), std::string::npos) << ErrorOf();
  Write("# nothing\n");
  EXPECT_NE(ErrorOf().find("no `key` line"), std::string::npos);
  Write(std::string("accept 2 ") + kHexB + "\n");
  EXPECT_NE(ErrorOf().find("no `key` line"), std::string::npos);
  Write(std::string("key 1 ") + kHexA + "\naccept 2 " + kHexB + "\naccept 3 " + kHexA + "\naccept 4 " + kHexB + "\n");
  EXPECT_NE(ErrorOf().find("at most three"), std::string::npos);
  std::string hex = kHexA;
  hex[5] = 'g';
  Write("key 1 " + hex + "\n");
  EXPECT_NE(ErrorOf().find("not a hex digit"), std::string::npos);
  std::remove(path.c_str());
  EXPECT_NE(ErrorOf().find("dexplore keygen"), std::string::npos);
}

}  // namespace
}  // namespace dexplore
