// Helpers of the sweep tests: study files written into the build tree.
#pragma once

#include "../command_runner.hpp"
#include "../text_file.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace sweeptest {

inline std::string work_dir(const std::string& name) {
  const std::string d = std::string(SOFTSERVO_BINARY_DIR) + "/test-runs/sweep/" + name;
  std::filesystem::create_directories(d);
  return d;
}

// Writes a study next to its outputs; `pipeline` lines refer to configs/ by absolute path.
inline std::string write_study(const std::string& name, const std::string& text) {
  const std::string path = work_dir(name) + "/study.toml";
  std::ofstream(path) << text;
  return path;
}

inline std::string linear_pipeline() { return std::string(SOFTSERVO_SOURCE_DIR) + "/configs/linear_point_2dof.toml"; }
inline std::string host() { return std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo"; }
using softservo::testing::read_text;

}  // namespace sweeptest
