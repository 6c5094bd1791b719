// Runs a whole task through the host program, as a user would, and returns
// its summary.json. The build tree's host; SOFTSERVO_TEST_HOST may name
// another build's (with SOFTSERVO_PLUGIN_PATH for the plugins). The run's
// outputs go to `out`, its console to `out`.txt. A run expected to end
// otherwise than converged (a timeout, a fault stop) passes must_succeed =
// false: it may exit 1 (ran, did not converge), never anything else (2 is a
// refused config, a signal a crash), and it still has to write its summary.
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
                               bool must_succeed = true) {
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  const char* host_env = std::getenv("SOFTSERVO_TEST_HOST");
  const std::string host = host_env ? host_env : std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo";
  const std::string cmd = host + " run " + config + " " + args + " --out " + out + " > " + out + ".txt 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO(cmd);
  REQUIRE_MESSAGE(WIFEXITED(rc), "the host did not exit normally (a crash?); console in " << out << ".txt");
  if (must_succeed)
    CHECK(WEXITSTATUS(rc) == 0);
  else
    CHECK_MESSAGE(WEXITSTATUS(rc) <= 1, "exit " << WEXITSTATUS(rc) << ": the run was refused or failed to start");
  std::ifstream f(out + "/summary.json");
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

}  // namespace simtest
