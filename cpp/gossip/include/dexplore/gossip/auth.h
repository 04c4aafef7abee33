#pragma once
/// @file auth.h
/// Authenticated gossip: every robot-to-robot message travels sealed in a
/// signed_t, an HMAC-SHA256 (OpenSSL) with the team key over the whole
/// encoding. The transmitter seals what it sends; every hop re-seals (a relay
/// authenticates its own copy, so the hop count needs no exemption). A
/// receiver opens: the envelope is well formed and from the radio's sender,
/// the key id is the current or the previous key, the tag matches, the
/// transmission time lies in its window, and the sender's sequence is new.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dexplore/gossip/messages.h"

namespace dexplore {

constexpr size_t kKeyBytes = 32;
constexpr size_t kTagBytes = 32;
/// signed_t's bytes around the payload: fingerprint, utime, sender, kind, key id, sequence, count; tag.
constexpr size_t kSealOverhead = 8 + 8 + 4 + 1 + 4 + 8 + 4 + kTagBytes;

struct TeamKey {
  int32_t id = 0;
  std::array<uint8_t, kKeyBytes> bytes{};
};

/// The keys a robot holds: the current one seals and opens; after a rotation
/// the previous one still opens, so robots can switch keys one at a time.
class KeyRing {
 public:
  KeyRing() = default;
  explicit KeyRing(TeamKey current, std::optional<TeamKey> previous = std::nullopt);

  /// Reads a key file (`dexplore keygen`): lines `key ID HEX` (64 hex digits),
  /// `#` comments; the first key is the current one, an optional second the
  /// previous one. @throws std::runtime_error naming the problem and the fix:
  /// missing or unreadable file, readable or writable by group or others,
  /// malformed line, duplicate id, no key, more than two keys.
  static KeyRing Load(const std::string& path);
  /// The fixed, public key of simulations without a key file: it measures
  /// what authentication costs; it keeps nothing secret.
  static KeyRing ForSimulation();

  const TeamKey& current() const { return current_; }
  /// The key with this id, or nullptr.
  const TeamKey* Find(int32_t id) const;

 private:
  TeamKey current_;
  std::optional<TeamKey> previous_;
};

/// Accepts each (sender, sequence) once: sequences above the highest seen,
/// and up to kWindow below it that were not seen yet (radio reordering), as
/// IPsec's anti-replay window does.
class ReplayGuard {
 public:
  static constexpr int64_t kWindow = 64;
  explicit ReplayGuard(int num_robots);
  bool Fresh(int sender, int64_t sequence) const;
  void Accept(int sender, int64_t sequence);

 private:
  struct Window {
    bool any = false;
    int64_t highest = 0;
    uint64_t seen = 0;  ///< bit k: highest - k was accepted
  };
  std::vector<Window> windows_;
};

struct AuthParams {
  double window_s = 2.0;    ///< transmissions older than this are rejected, seconds
  double future_s = 0.5;    ///< ... and later than now + this (clock skew), seconds
};

class Authenticator {
 public:
  /// Seals as robot `robot_id`; its sequence starts at `first_sequence` (a
  /// daemon starts from its wall clock, so a restart keeps it increasing).
  Authenticator(int robot_id, int num_robots, KeyRing keys, AuthParams params, int64_t first_sequence = 1);

  /// signed_t bytes of `payload` (an encoded plan_t / map_patch_t / pose_t) sent at `utime` (microseconds).
  void Seal(RadioKind kind, int64_t utime, const std::vector<uint8_t>& payload, std::vector<uint8_t>* out);

  /// Opens a message the radio delivered from `transmitter` at `now_s` (the
  /// receiver's clock, seconds). kNone: authentic and new; `payload` /
  /// `payload_size` then point at the inner message inside `data`. Otherwise
  /// kUnauthenticated (not sealed), kMalformed or kBadId (broken envelope, other
  /// kind or sender), kWrongKey (unknown key id or a tag that does not match),
  /// kReplayed (outside the time window, or a sequence seen before). Never throws.
  Reject Open(int transmitter, RadioKind kind, const uint8_t* data, size_t size, double now_s,
              const uint8_t** payload, size_t* payload_size) noexcept;

  int64_t next_sequence() const { return next_sequence_; }
  void set_next_sequence(int64_t sequence) { next_sequence_ = sequence; }
  const KeyRing& keys() const { return keys_; }

 private:
  int robot_id_;
  int num_robots_;
  KeyRing keys_;
  AuthParams params_;
  int64_t next_sequence_;
  ReplayGuard guard_;
};

/// If `data` is a well-formed signed_t, points `payload` / `payload_size` at its inner message and
/// returns true, without checking the tag (for observers: the simulator's pictures, logs).
bool SealedPayload(const uint8_t* data, size_t size, const uint8_t** payload, size_t* payload_size) noexcept;

/// HMAC-SHA256 of `data` with `key` (OpenSSL), for tests and tools.
std::array<uint8_t, kTagBytes> HmacSha256(const std::array<uint8_t, kKeyBytes>& key, const uint8_t* data, size_t size);

}  // namespace dexplore
