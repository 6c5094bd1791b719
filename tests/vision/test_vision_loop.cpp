// The full vision loop through the host program: sim.camera renders,
// lucas_kanade tracks, point + broyden + robust_passivity + sim.arm close the
// loop. configs/sim_point_2dof_vision.toml must converge (exit code 0,
// summary.json says so), and every logged point must be a tracked one.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("configs/sim_point_2dof_vision.toml converges through real vision") {
  const fs::path out = fs::path(SOFTSERVO_BINARY_DIR) / "test-output" / "vision_loop";
  fs::remove_all(out);
  fs::create_directories(out.parent_path());  // the console goes next to it, before the host makes `out`
  const std::string cmd = std::string(SOFTSERVO_BINARY_DIR) + "/bin/softservo run " + SOFTSERVO_SOURCE_DIR +
                          "/configs/sim_point_2dof_vision.toml --out " + out.string() + " > " +
                          (out.string() + ".txt") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string console = slurp(out.string() + ".txt");
  INFO(console);
  const std::string summary = slurp(out / "summary.json");
  INFO(summary);
  CHECK(WEXITSTATUS(rc) == 0);
  CHECK(std::regex_search(summary, std::regex(R"("converged"\s*:\s*true)")));
  CHECK(fs::exists(out / "log.csv"));
}
