// A stable 64-bit hash of text (FNV-1a, finalised), written as 16 hex digits: the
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

// FNV-1a followed by the splitmix64 finaliser, so that texts differing in
// their last character (seed=1, seed=2) differ in every digit.
inline std::uint64_t stable_hash(std::string_view text) {
  std::uint64_t z = fnv1a64(text);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline std::string hex64(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = digits[h & 0xf];
  return s;
}

}  // namespace softservo::host
