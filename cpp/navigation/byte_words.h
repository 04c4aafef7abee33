#pragma once
// Eight bytes of a grid's byte array as one word (internal to the navigation area): the
// frontier scan and the lazy field's flood test eight cells at a time.

#include <cstdint>
#include <cstring>

namespace dexplore::byte_words {

// The eight bytes from p (any alignment).
inline uint64_t Load8(const uint8_t* p) {
  uint64_t word;
  std::memcpy(&word, p, sizeof word);
  return word;
}

// Whether none of the eight bytes is zero (the classic zero-byte test).
inline bool NoZeroByte(uint64_t x) { return ((x - 0x0101010101010101ull) & ~x & 0x8080808080808080ull) == 0; }

}  // namespace dexplore::byte_words
