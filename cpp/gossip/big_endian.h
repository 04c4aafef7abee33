// LCM's wire integers and doubles are big-endian (a double as its 64-bit pattern). Internal to
// dexplore_gossip: the message decoders and the endpoint's relay-copy check read them alike.
#pragma once

#include <cstdint>
#include <cstring>

namespace dexplore::big_endian {

inline uint32_t ReadU32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
inline int32_t ReadI32(const uint8_t* p) { return static_cast<int32_t>(ReadU32(p)); }
inline uint64_t ReadU64(const uint8_t* p) { return (uint64_t{ReadU32(p)} << 32) | ReadU32(p + 4); }
inline int64_t ReadI64(const uint8_t* p) { return static_cast<int64_t>(ReadU64(p)); }
inline double ReadF64(const uint8_t* p) {
  const uint64_t bits = ReadU64(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace dexplore::big_endian
