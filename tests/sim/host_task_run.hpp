// Runs a whole task through the host program, as a user would, and returns
// its summary.json. The build tree's host; SOFTSERVO_TEST_HOST may name
// another build's (with SOFTSERVO_PLUGIN_PATH for the plugins). The run's
// outputs go to `out`, its console to `out`.txt. A run that does not
// converge exits with 1: expect_success = false accepts that (a probe run
// stopped by its duration).
#pragma once

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>

namespace simtest {

inline nlohmann::json run_task(const std::string& config, const std::string& out, const std::string& args,
                               bool expect_success = true) {
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  const char* host_env = std::getenv("SOFTSERVO_TEST_HOST");
  const std::string host = host_env ? host_env : std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo";
  const std::string cmd = host + " run " + config + " " + args + " --out " + out + " > " + out + ".txt 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO(cmd);
  if (expect_success) CHECK(WEXITSTATUS(rc) == 0);
  else CHECK(WEXITSTATUS(rc) <= 1);
  std::ifstream f(out + "/summary.json");
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

}  // namespace simtest
