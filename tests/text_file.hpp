// The whole contents of a text file, for tests that read what a run wrote
// ("" when it cannot be opened). No softservo headers.
#pragma once

#include <fstream>
#include <iterator>
#include <string>

namespace softservo::testing {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace softservo::testing
