// A stable 64-bit hash of text (FNV-1a), written as 16 hex digits: the
// "resolved config hash" a study compares to decide whether a case's outputs
// are still those of its configuration. Not cryptographic; it only has to
// change when the text changes and be the same on every machine and build.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace softservo::host {

inline std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

inline std::string hex64(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = digits[h & 0xf];
  return s;
}

}  // namespace softservo::host
