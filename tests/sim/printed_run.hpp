// What the end-to-end task tests read from a program's printed output and
// print of a run: a command run through the shell with its output in a file
// (`softservo find-target`, scripts/find_target.sh), the vectors it printed
// as `name = [a, b, ...]`, and one line of a run's summary.
#pragma once

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace simtest {

// Runs `cmd` (a shell command line) with its output in `printed`; requires
// that it exited 0 and returns what it printed.
inline std::string printed_by(const std::string& cmd, const std::string& printed) {
  const std::string line = cmd + " > '" + printed + "' 2>&1";
  INFO(line);
  const int rc = std::system(line.c_str());
  REQUIRE(WIFEXITED(rc));
  REQUIRE_MESSAGE(WEXITSTATUS(rc) == 0, "output in " << printed);
  std::ifstream f(printed);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The values of the first `name = [a, b, ...]` in `text`.
inline std::vector<double> printed_vector(const std::string& text, const std::string& name) {
  const auto at = text.find(name + " = [");
  REQUIRE_MESSAGE(at != std::string::npos, "no " << name << " printed:\n" << text);
  const auto from = at + name.size() + 4;
  std::istringstream in(text.substr(from, text.find(']', at) - from));
  std::vector<double> v;
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
  return v;
}

// One line of a run's summary.json: how it ended, and its noise estimate.
inline void print_outcome(const std::string& what, const nlohmann::json& s) {
  std::printf("%s: converged=%d converge_time=%s final_error_norm=%.4f noise=%s wall=%.2fs\n", what.c_str(),
              s.value("converged", false), s["converge_time_s"].dump().c_str(), s.value("final_error_norm", -1.0),
              s["noise"].dump().c_str(), s.value("wall_time_s", -1.0));
}

}  // namespace simtest
