#include "dexplore/gossip/auth.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/sha.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <dexplore_msgs/signed_t.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dexplore {

static_assert(static_cast<int>(RadioKind::kPlan) == dexplore_msgs::signed_t::KIND_PLAN, "");
static_assert(static_cast<int>(RadioKind::kMap) == dexplore_msgs::signed_t::KIND_MAP, "");
static_assert(static_cast<int>(RadioKind::kBeacon) == dexplore_msgs::signed_t::KIND_BEACON, "");

namespace {

void PutBE(uint64_t v, int bytes, std::vector<uint8_t>* out) {
  for (int i = bytes - 1; i >= 0; --i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

uint64_t GetBE(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::array<uint8_t, kTagBytes> HmacSha256(const std::array<uint8_t, kKeyBytes>& key, const uint8_t* data,
                                          size_t size) {
  std::array<uint8_t, kTagBytes> tag{};
  unsigned int len = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data, size, tag.data(), &len) == nullptr ||
      len != kTagBytes)
    throw std::runtime_error("HMAC-SHA256 failed (OpenSSL)");
  return tag;
}

// -- keys -------------------------------------------------------------------------------------

KeyRing::KeyRing(TeamKey current, std::vector<TeamKey> accepted)
    : current_(current), accepted_(std::move(accepted)) {
  if (accepted_.size() > kMaxAccepted)
    throw std::invalid_argument("a key ring holds the current key and at most two accepted ones");
  for (size_t i = 0; i < accepted_.size(); ++i) {
    if (accepted_[i].id == current_.id) throw std::invalid_argument("an accepted key must have another id than the current one");
    for (size_t j = 0; j < i; ++j)
      if (accepted_[j].id == accepted_[i].id) throw std::invalid_argument("two accepted keys have the same id");
  }
}

const TeamKey* KeyRing::Find(int32_t id) const {
  if (id == current_.id) return &current_;
  for (const TeamKey& k : accepted_)
    if (k.id == id) return &k;
  return nullptr;
}

KeyRing KeyRing::ForSimulation() {
  TeamKey key;
  key.id = kSimulationKeyId;
  static const char kLabel[] = "dexplore simulation team key (public: measures the cost, keeps no secret)";
  SHA256(reinterpret_cast<const unsigned char*>(kLabel), sizeof(kLabel) - 1, key.bytes.data());
  return KeyRing(key);
}

KeyRing KeyRing::Load(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT)
      throw std::runtime_error("key file " + path + " not found; create one with `dexplore keygen " + path + "`");
    throw std::runtime_error("key file " + path + ": cannot read it (" + std::strerror(errno) +
                             "); check the path and its permissions");
  }
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error("key file " + path + " is not a regular file; give the file dexplore keygen wrote");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error("key file " + path + " is readable or writable by group or others (mode " + mode +
                             "); a team key must stay secret: chmod 600 " + path);
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read key file " + path);
  std::vector<TeamKey> keys;
  int current = -1;  // index of the current key in keys
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string word, id_text, hex, extra;
    if (!(words >> word)) continue;
    const std::string where = "key file " + path + " line " + std::to_string(number) + ": ";
    if ((word != "key" && word != "accept") || !(words >> id_text >> hex) || (words >> extra))
      throw std::runtime_error(where + "expected `key ID HEX` or `accept ID HEX` (64 hex digits); regenerate "
                               "with dexplore keygen");
    TeamKey key;
    try {
      if (id_text.empty() || id_text.size() > 10 ||
          !std::all_of(id_text.begin(), id_text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        throw std::invalid_argument("id");
      const long long id = std::stoll(id_text);
      if (id > 2147483647LL || id == kSimulationKeyId) throw std::invalid_argument("id");
      key.id = static_cast<int32_t>(id);
    } catch (const std::exception&) {
      throw std::runtime_error(where + "key id must be an integer in 1..2147483647 (0 is the public simulation "
                               "key's), got '" + id_text + "'");
    }
    if (hex.size() != 2 * kKeyBytes)
      throw std::runtime_error(where + "a key is 64 hex digits (32 bytes), got " + std::to_string(hex.size()));
    for (size_t i = 0; i < kKeyBytes; ++i) {
      const int hi = HexDigit(hex[2 * i]), lo = HexDigit(hex[2 * i + 1]);
      if (hi < 0 || lo < 0) throw std::runtime_error(where + "the key has a character that is not a hex digit");
      key.bytes[i] = static_cast<uint8_t>(hi * 16 + lo);
    }
    for (const TeamKey& k : keys)
      if (k.id == key.id) throw std::runtime_error(where + "key id " + id_text + " appears twice");
    // The first `key` line is the current key; every other key only opens.
    if (word == "key" && current < 0) {
      current = static_cast<int>(keys.size());
    }
    keys.push_back(key);
  }
  if (current < 0)
    throw std::runtime_error("key file " + path + " holds no `key` line (the current key); create one with "
                             "dexplore keygen");
  if (keys.size() > 1 + KeyRing::kMaxAccepted)
    throw std::runtime_error("key file " + path + " holds " + std::to_string(keys.size()) +
                             " keys; at most three (the current one, a staged next one and the previous one)");
  std::vector<TeamKey> accepted;
  for (size_t i = 0; i < keys.size(); ++i)
    if (static_cast<int>(i) != current) accepted.push_back(keys[i]);
  return KeyRing(keys[static_cast<size_t>(current)], std::move(accepted));
}

// -- replay ------------------------------------------------------------------------------------

ReplayGuard::ReplayGuard(int num_robots, AuthParams params)
    : params_(params), windows_(static_cast<size_t>(std::max(num_robots, 0))) {}

// Differences in unsigned arithmetic: any two int64 values (even extreme ones a key holder
// could send) give a defined distance.
static uint64_t Distance(int64_t hi, int64_t lo) { return static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo); }

Reject ReplayGuard::Check(int sender, int64_t epoch, int64_t sequence, double now_s) const {
  if (sender < 0 || static_cast<size_t>(sender) >= windows_.size()) return Reject::kBadId;
  const Window& w = windows_[static_cast<size_t>(sender)];
  if (!w.any) return Reject::kNone;
  if (epoch < w.epoch) return Reject::kReplayed;  // an earlier boot of the sender
  // What a sender can have sent since we last accepted one of its messages.
  const double elapsed = std::max(0.0, now_s - w.last_accept_s);
  const double reach = static_cast<double>(params_.max_burst) + params_.max_rate_hz * elapsed;
  if (epoch > w.epoch) {
    // A restart per second at most; its sequence starts again from 1.
    const double restarts = static_cast<double>(Distance(epoch, w.epoch));
    if (restarts > 1.0 + elapsed || static_cast<double>(sequence) > reach) return Reject::kImplausible;
    return Reject::kNone;
  }
  if (sequence > w.highest)
    return static_cast<double>(Distance(sequence, w.highest)) > reach ? Reject::kImplausible : Reject::kNone;
  const uint64_t behind = Distance(w.highest, sequence);
  if (behind >= static_cast<uint64_t>(kWindow)) return Reject::kReplayed;
  return ((w.seen >> behind) & 1u) == 0 ? Reject::kNone : Reject::kReplayed;
}

void ReplayGuard::Accept(int sender, int64_t epoch, int64_t sequence, double now_s) {
  Window& w = windows_.at(static_cast<size_t>(sender));
  w.last_accept_s = now_s;
  if (!w.any || epoch > w.epoch) {
    w.any = true;
    w.epoch = epoch;
    w.highest = sequence;
    w.seen = 1;
  } else if (sequence > w.highest) {
    const uint64_t shift = Distance(sequence, w.highest);
    w.seen = shift >= static_cast<uint64_t>(kWindow) ? 1 : (w.seen << shift) | 1u;
    w.highest = sequence;
  } else {
    const uint64_t behind = Distance(w.highest, sequence);
    if (behind < static_cast<uint64_t>(kWindow)) w.seen |= uint64_t{1} << behind;
  }
}

// -- sealing -----------------------------------------------------------------------------------

Authenticator::Authenticator(int robot_id, int num_robots, KeyRing keys, AuthParams params, int64_t boot_epoch)
    : robot_id_(robot_id), num_robots_(num_robots), keys_(std::move(keys)), params_(params),
      boot_epoch_(boot_epoch), guard_(num_robots, params) {
  if (robot_id < 0 || robot_id >= num_robots) throw std::invalid_argument("Authenticator: robot id outside the team");
  if (!(params.max_rate_hz > 0) || params.max_burst < 0)
    throw std::invalid_argument("Authenticator: max_rate_hz must be > 0 and max_burst >= 0");
  if (boot_epoch < 1) throw std::invalid_argument("Authenticator: the boot epoch starts at 1");
}

void Authenticator::Seal(RadioKind kind, const std::vector<uint8_t>& payload, std::vector<uint8_t>* out) {
  out->clear();
  out->reserve(payload.size() + kSealOverhead);
  PutBE(static_cast<uint64_t>(dexplore_msgs::signed_t::getHash()), 8, out);
  PutBE(static_cast<uint64_t>(boot_epoch_), 8, out);
  PutBE(static_cast<uint32_t>(robot_id_), 4, out);
  out->push_back(static_cast<uint8_t>(kind));
  PutBE(static_cast<uint32_t>(keys_.current().id), 4, out);
  PutBE(static_cast<uint64_t>(next_sequence_++), 8, out);
  PutBE(static_cast<uint32_t>(payload.size()), 4, out);
  out->insert(out->end(), payload.begin(), payload.end());
  const auto tag = HmacSha256(keys_.current().bytes, out->data(), out->size());
  out->insert(out->end(), tag.begin(), tag.end());
}

bool SealedPayload(const uint8_t* data, size_t size, const uint8_t** payload, size_t* payload_size) noexcept {
  if (!FingerprintIs(data, size, dexplore_msgs::signed_t::getHash()) || size < kSealOverhead) return false;
  const int32_t num_bytes = static_cast<int32_t>(GetBE(data + 8 + 25, 4));
  if (num_bytes < 0 || static_cast<size_t>(num_bytes) != size - kSealOverhead) return false;
  *payload = data + 37;
  *payload_size = static_cast<size_t>(num_bytes);
  return true;
}

Reject Authenticator::Open(int transmitter, RadioKind kind, const uint8_t* data, size_t size, double now_s,
                           const uint8_t** payload, size_t* payload_size) noexcept {
  if (!FingerprintIs(data, size, dexplore_msgs::signed_t::getHash())) return Reject::kUnauthenticated;
  if (size < kSealOverhead) return Reject::kMalformed;
  const uint8_t* p = data + 8;
  const int64_t epoch = static_cast<int64_t>(GetBE(p, 8));
  const int32_t sender = static_cast<int32_t>(GetBE(p + 8, 4));
  const int8_t msg_kind = static_cast<int8_t>(p[12]);
  const int32_t key_id = static_cast<int32_t>(GetBE(p + 13, 4));
  const int64_t sequence = static_cast<int64_t>(GetBE(p + 17, 8));
  const int32_t num_bytes = static_cast<int32_t>(GetBE(p + 25, 4));
  if (num_bytes < 0 || static_cast<size_t>(num_bytes) != size - kSealOverhead) return Reject::kMalformed;
  if (sender != transmitter || sender < 0 || sender >= num_robots_) return Reject::kBadId;
  if (msg_kind != static_cast<int8_t>(kind)) return Reject::kMalformed;
  const TeamKey* key = keys_.Find(key_id);
  if (key == nullptr) return Reject::kWrongKey;
  std::array<uint8_t, kTagBytes> tag{};
  try {
    tag = HmacSha256(key->bytes, data, size - kTagBytes);
  } catch (...) {
    return Reject::kWrongKey;
  }
  if (CRYPTO_memcmp(tag.data(), data + size - kTagBytes, kTagBytes) != 0) return Reject::kWrongKey;
  // Authentic from here on: the boot epoch and the sequence say whether it is new.
  const Reject fresh = guard_.Check(sender, epoch, sequence, now_s);
  if (fresh != Reject::kNone) return fresh;
  guard_.Accept(sender, epoch, sequence, now_s);
  *payload = data + 37;
  *payload_size = static_cast<size_t>(num_bytes);
  return Reject::kNone;
}

}  // namespace dexplore
