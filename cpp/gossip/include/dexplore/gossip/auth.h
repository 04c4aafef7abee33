#pragma once
/// @file auth.h
/// Authenticated gossip: every robot-to-robot message travels sealed in a
/// signed_t, an HMAC-SHA256 (OpenSSL) with the team key over the whole
/// encoding. The transmitter seals what it sends; every hop re-seals (a relay
/// authenticates its own copy, so the hop count needs no exemption). A
/// receiver opens: the envelope is well formed and from the radio's sender,
/// the key id is one the robot holds, the tag matches, and the sender's
/// (boot epoch, sequence) is new and plausible. No clock is compared: robots'
/// clocks need not agree (docs/robots.md, "Time").

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dexplore/gossip/messages.h"

namespace dexplore {

constexpr size_t kKeyBytes = 32;
/// The public simulation key's id (KeyRing::ForSimulation); no key file may use it.
constexpr int32_t kSimulationKeyId = 0;
constexpr size_t kTagBytes = 32;
/// signed_t's bytes around the payload: fingerprint, boot epoch, sender, kind, key id, sequence, count; tag.
constexpr size_t kSealOverhead = 8 + 8 + 4 + 1 + 4 + 8 + 4 + kTagBytes;

struct TeamKey {
  int32_t id = 0;
  std::array<uint8_t, kKeyBytes> bytes{};
};

/// The keys a robot holds: the current one seals and opens; up to two more
/// only open (accepted). Rotation is two-phase, so the team never splits:
/// every robot first accepts the new key (staged), then robots seal with it
/// one by one while still accepting the old one (docs/robots.md, "Rotation").
class KeyRing {
 public:
  static constexpr size_t kMaxAccepted = 2;
  KeyRing() = default;
  /// @throws std::invalid_argument for a repeated id or more than kMaxAccepted accepted keys.
  explicit KeyRing(TeamKey current, std::vector<TeamKey> accepted = {});

  /// Reads a key file (`dexplore keygen`): a line `key ID HEX` (64 hex
  /// digits) for the current key, lines `accept ID HEX` for keys that only
  /// open (a second `key` line, as older files have, is accepted too), `#`
  /// comments. @throws std::runtime_error naming the problem and the fix:
  /// missing or unreadable file, readable or writable by group or others,
  /// malformed line, duplicate or reserved id, no current key, more than three keys.
  static KeyRing Load(const std::string& path);
  /// The fixed, public key of simulations without a key file: it measures
  /// what authentication costs; it keeps nothing secret.
  static KeyRing ForSimulation();

  const TeamKey& current() const { return current_; }
  const std::vector<TeamKey>& accepted() const { return accepted_; }
  /// The key with this id, or nullptr.
  const TeamKey* Find(int32_t id) const;

 private:
  TeamKey current_;
  std::vector<TeamKey> accepted_;
};

struct AuthParams {
  /// A sender's sequence may run ahead of the last one accepted by at most
  /// max_burst + max_rate_hz x the seconds since (this robot's clock): a
  /// message cannot jump a sender's counter far ahead and lock it out.
  double max_rate_hz = 5000.0;
  int64_t max_burst = 100000;
};

/// Accepts each (sender, boot epoch, sequence) once. Within an epoch:
/// sequences above the highest seen, and up to kWindow below it that were not
/// seen yet (radio reordering), as IPsec's anti-replay window does. A higher
/// epoch is the sender restarted (the daemon persists and increments it at
/// every start, whatever its clock says): its window starts again. A lower
/// epoch is an old boot: replayed. A sequence or an epoch that runs ahead
/// faster than a robot can send (AuthParams) is implausible.
class ReplayGuard {
 public:
  static constexpr int64_t kWindow = 64;
  explicit ReplayGuard(int num_robots, AuthParams params = {});
  /// kNone (new), kReplayed or kImplausible, for a message opened at `now_s`.
  Reject Check(int sender, int64_t epoch, int64_t sequence, double now_s) const;
  void Accept(int sender, int64_t epoch, int64_t sequence, double now_s);

 private:
  struct Window {
    bool any = false;
    int64_t epoch = 0;
    int64_t highest = 0;
    uint64_t seen = 0;  ///< bit k: highest - k was accepted
    double last_accept_s = 0.0;
  };
  AuthParams params_;
  std::vector<Window> windows_;
};

class Authenticator {
 public:
  /// Seals as robot `robot_id` in boot epoch `boot_epoch` (a daemon reads and
  /// increments it on disk at every start; simulations run epoch 1); the
  /// sequence starts at 1 in every epoch.
  Authenticator(int robot_id, int num_robots, KeyRing keys, AuthParams params, int64_t boot_epoch = 1);

  /// signed_t bytes of `payload` (an encoded plan_t / map_patch_t / pose_t).
  void Seal(RadioKind kind, const std::vector<uint8_t>& payload, std::vector<uint8_t>* out);

  /// Opens a message the radio delivered from `transmitter` at `now_s` (the
  /// receiver's clock, seconds; only differences of it are used). kNone:
  /// authentic and new; `payload` / `payload_size` then point at the inner
  /// message inside `data`. Otherwise kUnauthenticated (not sealed), kMalformed
  /// or kBadId (broken envelope, other kind or sender), kWrongKey (unknown key
  /// id or a tag that does not match), kReplayed (an old boot epoch, or a
  /// sequence seen before or too far behind), kImplausible (ReplayGuard). Never throws.
  Reject Open(int transmitter, RadioKind kind, const uint8_t* data, size_t size, double now_s,
              const uint8_t** payload, size_t* payload_size) noexcept;

  int64_t next_sequence() const { return next_sequence_; }
  int64_t boot_epoch() const { return boot_epoch_; }
  const KeyRing& keys() const { return keys_; }

 private:
  int robot_id_;
  int num_robots_;
  KeyRing keys_;
  AuthParams params_;
  int64_t boot_epoch_;
  int64_t next_sequence_ = 1;
  ReplayGuard guard_;
};

/// If `data` is a well-formed signed_t, points `payload` / `payload_size` at its inner message and
/// returns true, without checking the tag (for observers: the simulator's pictures, logs).
bool SealedPayload(const uint8_t* data, size_t size, const uint8_t** payload, size_t* payload_size) noexcept;

/// HMAC-SHA256 of `data` with `key` (OpenSSL), for tests and tools.
std::array<uint8_t, kTagBytes> HmacSha256(const std::array<uint8_t, kKeyBytes>& key, const uint8_t* data, size_t size);

}  // namespace dexplore
