// What authenticating a message costs: the team key's HMAC-SHA256 (what the
// robots do) next to per-robot Ed25519 signatures (what they could do; OpenSSL).
#include <openssl/evp.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <vector>

#include "dexplore/bench/benchmarks.h"
#include "dexplore/gossip/auth.h"
#include "dexplore/gossip/plan_codec.h"

namespace dexplore {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// A typical plan message: 16 waypoints.
std::vector<uint8_t> SamplePlan() {
  PeerPlan p;
  p.source_id = p.sender_id = 1;
  p.sequence = 1;
  for (int k = 0; k < 16; ++k) p.waypoints.emplace_back(0.5 * k, 0.25 * k);
  return EncodePlan(p, 0.0);
}

struct PkeyDeleter {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct MdCtxDeleter {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};

std::unique_ptr<EVP_PKEY, PkeyDeleter> Ed25519Key() {
  EVP_PKEY* key = nullptr;
  EVP_PKEY_CTX* ctx = EVP_PKEY_CTX_new_id(EVP_PKEY_ED25519, nullptr);
  if (ctx == nullptr || EVP_PKEY_keygen_init(ctx) <= 0 || EVP_PKEY_keygen(ctx, &key) <= 0) {
    EVP_PKEY_CTX_free(ctx);
    throw std::runtime_error("bench_auth: Ed25519 key generation failed (OpenSSL)");
  }
  EVP_PKEY_CTX_free(ctx);
  return std::unique_ptr<EVP_PKEY, PkeyDeleter>(key);
}

}  // namespace

std::map<std::string, double> BenchAuth(double seconds) {
  const std::vector<uint8_t> payload = SamplePlan();
  std::map<std::string, double> out;
  out["auth_payload_bytes"] = static_cast<double>(payload.size());

  // The team key: seal, then open (a new sequence each time, as on the radio).
  TeamKey key;
  key.id = 1;
  key.bytes.fill(0x5a);
  Authenticator tx(0, 2, KeyRing(key), AuthParams{});
  Authenticator rx(1, 2, KeyRing(key), AuthParams{});
  std::vector<uint8_t> sealed;
  int64_t n = 0;
  const auto t0 = Clock::now();
  for (; Seconds(t0, Clock::now()) < 0.5 * seconds; ++n) {
    tx.Seal(RadioKind::kPlan, payload, &sealed);
    const uint8_t* inner = nullptr;
    size_t inner_size = 0;
    if (rx.Open(0, RadioKind::kPlan, sealed.data(), sealed.size(), 1e-6 * static_cast<double>(n), &inner,
                &inner_size) != Reject::kNone)
      throw std::runtime_error("bench_auth: a sealed message did not open");
  }
  const double hmac_s = Seconds(t0, Clock::now());
  out["auth_hmac_messages_per_s"] = static_cast<double>(n) / hmac_s;
  out["auth_hmac_us_per_message"] = 1e6 * hmac_s / static_cast<double>(n);
  out["auth_hmac_overhead_bytes"] = static_cast<double>(kSealOverhead);

  // Per-robot Ed25519: the sender signs once, each receiver verifies.
  const auto pkey = Ed25519Key();
  std::unique_ptr<EVP_MD_CTX, MdCtxDeleter> ctx(EVP_MD_CTX_new());
  std::vector<uint8_t> signature(64);
  int64_t m = 0;
  double sign_s = 0.0, verify_s = 0.0;
  const auto t1 = Clock::now();
  for (; Seconds(t1, Clock::now()) < 0.5 * seconds; ++m) {
    size_t length = signature.size();
    const auto a = Clock::now();
    if (EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, pkey.get()) <= 0 ||
        EVP_DigestSign(ctx.get(), signature.data(), &length, payload.data(), payload.size()) <= 0)
      throw std::runtime_error("bench_auth: Ed25519 signing failed (OpenSSL)");
    const auto b = Clock::now();
    if (EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, pkey.get()) <= 0 ||
        EVP_DigestVerify(ctx.get(), signature.data(), length, payload.data(), payload.size()) != 1)
      throw std::runtime_error("bench_auth: an Ed25519 signature did not verify");
    const auto c = Clock::now();
    sign_s += Seconds(a, b);
    verify_s += Seconds(b, c);
  }
  out["auth_ed25519_sign_us"] = 1e6 * sign_s / static_cast<double>(m);
  out["auth_ed25519_verify_us"] = 1e6 * verify_s / static_cast<double>(m);
  out["auth_ed25519_us_per_message"] = 1e6 * (sign_s + verify_s) / static_cast<double>(m);
  // A signature (64 bytes) replaces the tag (32): the rest of the envelope stays.
  out["auth_ed25519_overhead_bytes"] = static_cast<double>(kSealOverhead - kTagBytes + 64);
  out["auth_ed25519_vs_hmac_time"] = out["auth_ed25519_us_per_message"] / out["auth_hmac_us_per_message"];
  return out;
}

}  // namespace dexplore
