// Random mutation of a text or byte string: flipped bytes, deleted,
// duplicated or cut runs and inserted tokens that reach the readers' edge
// cases. Deterministic for a given generator state.
#pragma once

#include <random>
#include <string>
#include <vector>

namespace flocktrack::fuzz {

// Bytes and tokens that reach the readers' edge cases.
inline const std::vector<std::string>& edge_tokens() {
  static const std::vector<std::string> tokens = {
      "0", "-1", "1e308", "-1e308", "nan", "inf", "1e-320", "2147483648", "99999999999", "\"", "{", "}", ":", ",",
      "\n", "\r", "\xff", std::string(1, '\0'), "/../", "..", "/etc/passwd", "/dev/zero", "agents: 1000000",
      "name: \"/../x\"", "replay { csv: \"/etc/passwd\" }", "dimensions: 3", "#", " ", "9e9", "0x10", "1,2,3,4,5",
      "id,qx,qy,px,py\n",
      // record.pb: a huge varint size, a frame tag, a zero, a negative varint
      std::string("\xff\xff\xff\xff\x0f", 5), std::string("\x0a", 1), std::string("\x12\x02\x08\x05", 4),
      std::string("\xff\xff\xff\xff\xff\xff\xff\xff\xff\x01", 10)};
  return tokens;
}

inline std::string mutate(std::string text, std::mt19937_64& rng) {
  const auto& tokens = edge_tokens();
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = text.empty() ? 0 : rng() % (text.size() + 1);
    switch (rng() % 5) {
      case 0:  // flip a byte
        if (!text.empty()) text[at % text.size()] = static_cast<char>(rng() % 256);
        break;
      case 1:  // delete a run
        if (!text.empty()) text.erase(at % text.size(), 1 + rng() % 16);
        break;
      case 2:  // insert a token
        text.insert(at, tokens[rng() % tokens.size()]);
        break;
      case 3: {  // duplicate a run
        if (text.empty()) break;
        const std::size_t from = rng() % text.size();
        text.insert(at, text.substr(from, 1 + rng() % 64));
        break;
      }
      default:  // cut the end
        text.resize(at);
        break;
    }
  }
  return text;
}

// n random bytes.
inline std::vector<std::uint8_t> random_bytes(std::size_t n, std::mt19937_64& rng) {
  std::vector<std::uint8_t> b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

}  // namespace flocktrack::fuzz
