#include "dexplore/gossip/channels.h"

#include <cctype>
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

std::optional<ParsedChannel> ChannelNames::Parse(const std::string& channel) {
  static const char* const kNames[] = {"POSE",   "SCAN",    "LOCAL_MAP", "GOAL",   "GOAL_RESULT",
                                       "STATUS", "BELIEF",  "TX_PLAN",   "TX_MAP", "TX_BEACON", "RADIO_TICK"};
  ParsedChannel out;
  size_t pos = 0;
  while (pos < channel.size() && std::isalpha(static_cast<unsigned char>(channel[pos]))) ++pos;
  if (pos == 0) return std::nullopt;
  out.prefix = channel.substr(0, pos);
  if (!ReadId(channel, &pos, &out.robot) || !Expect(channel, &pos, "_")) return std::nullopt;
  const std::string rest = channel.substr(pos);
  for (const char* name : kNames)
    if (rest == name) {
      out.name = name;
      return out;
    }
  RadioKind kind;
  if (Expect(channel, &pos, "RX") && ReadId(channel, &pos, &out.transmitter) && Expect(channel, &pos, "_") &&
      ReadKind(channel, pos, &kind)) {
    out.name = std::string("RX_") + RadioKindName(kind);
    return out;
  }
  return std::nullopt;
}

}  // namespace dexplore
