#include "config/key_path.hpp"

#include "softservo/error.hpp"

#include <stdexcept>

namespace softservo::host {

std::vector<KeySegment> parse_key_path(const std::string& key) {
  std::vector<KeySegment> out;
  std::size_t i = 0;
  while (i < key.size()) {
    const std::size_t end = key.find_first_of(".[", i);
    KeySegment seg{key.substr(i, end == std::string::npos ? std::string::npos : end - i), -1};
    i = end == std::string::npos ? key.size() : end;
    if (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos) throw Error("bad key '" + key + "': missing ']'");
      try {
        std::size_t used = 0;
        seg.index = std::stoi(key.substr(i + 1, close - i - 1), &used);
        if (used != close - i - 1 || seg.index < 0) throw std::invalid_argument("index");
      } catch (const std::exception&) {
        throw Error("bad key '" + key + "': array index must be a non-negative integer");
      }
      i = close + 1;
    }
    if (seg.name.empty()) throw Error("bad key '" + key + "': empty name");
    out.push_back(seg);
    if (i < key.size()) {
      if (key[i] != '.') throw Error("bad key '" + key + "': expected '.' after ']'");
      ++i;
      if (i == key.size()) throw Error("bad key '" + key + "': ends with '.'");
    }
  }
  if (out.empty()) throw Error("empty key");
  return out;
}

}  // namespace softservo::host
