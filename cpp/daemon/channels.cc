#include "dexplore/daemon/channels.h"

#include <cstring>

namespace dexplore {

namespace {
// Reads a decimal robot id (no sign, no leading zeros, < 10^6) at s[*pos].
bool ReadId(const std::string& s, size_t* pos, int* id) {
  size_t p = *pos;
  int value = 0, digits = 0;
  while (p < s.size() && s[p] >= '0' && s[p] <= '9') {
    if (digits == 0 && s[p] == '0' && p + 1 < s.size() && s[p + 1] >= '0' && s[p + 1] <= '9') return false;
    value = value * 10 + (s[p] - '0');
    ++p;
    if (++digits > 6) return false;
  }
  if (digits == 0) return false;
  *pos = p;
  *id = value;
  return true;
}

bool ReadKind(const std::string& s, size_t pos, RadioKind* kind) {
  const std::string rest = s.substr(pos);
  for (int k = 0; k < kNumRadioKinds; ++k)
    if (rest == RadioKindName(static_cast<RadioKind>(k))) {
      *kind = static_cast<RadioKind>(k);
      return true;
    }
  return false;
}

bool Expect(const std::string& s, size_t* pos, const char* text) {
  const size_t n = std::strlen(text);
  if (s.compare(*pos, n, text) != 0) return false;
  *pos += n;
  return true;
}
}  // namespace

bool ChannelNames::ParseTx(const std::string& channel, int* transmitter, RadioKind* kind) const {
  size_t pos = 0;
  return Expect(channel, &pos, prefix.c_str()) && ReadId(channel, &pos, transmitter) && Expect(channel, &pos, "_TX_") &&
         ReadKind(channel, pos, kind);
}

bool ChannelNames::ParseRx(const std::string& channel, int* receiver, int* transmitter, RadioKind* kind) const {
  size_t pos = 0;
  return Expect(channel, &pos, prefix.c_str()) && ReadId(channel, &pos, receiver) && Expect(channel, &pos, "_RX") &&
         ReadId(channel, &pos, transmitter) && Expect(channel, &pos, "_") && ReadKind(channel, pos, kind);
}

}  // namespace dexplore
