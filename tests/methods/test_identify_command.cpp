// `softservo identify` end to end on the linear test world (s = s0 + B x, a
// mock robot): the testing deformations run through the host's own loop, and
// the fitted eq.-(5) parameters are the world's s0 and B; a pipeline whose
// estimator offers no identification (softservo::Identifiable) is refused as
// a usage error naming it.
#include "cli/commands.hpp"
#include "estimators/parameter_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace softservo;

namespace {

const char* kPipeline = R"(
[task]
name = "identify-linear"
period = 0.004
duration = 5.0
tolerance = [1.0, 1.0]
seed = 1

[tracker]
plugin = "linear"
initial_points = [[300.0, 200.0]]
B = [[2.0, 0.3], [-0.4, 1.5]]

[[features]]
plugin = "point"
points = [0]
target = [340.0, 250.0]

[estimator]
plugin = "least_squares"
degrees = [[3, 2], [2, 3]]
file = "b.toml"
identify_amplitude = 10.0
identify_duration = 20.0

[controller]
plugin = "robust_passivity"

[[robots]]
plugin = "mock"
dof = 2
initial_x = [0.0, 0.0]

[safety]
max_velocity = 100.0   # stated, as every pipeline states its limits; the excitation stays far below
)";

std::filesystem::path write_pipeline(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "softservo_methods_identify";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

}  // namespace

TEST_CASE("identify fits the linear world's s0 and B through the host loop") {
  const auto config = write_pipeline("ls.toml", kPipeline);
  const auto out = config.parent_path() / "b.toml";
  std::filesystem::remove(out);
  host::CommonOptions common;
  common.plugin_paths = {SOFTSERVO_PLUGIN_DIR};
  REQUIRE(host::identify_command(common, config.string(), {}, out.string()) == host::kExitOk);
  const auto file = estimators::read_parameter_file(out.string());
  const Vector& b = file.parameters;  // η0 = 300 + 2 x0 + 0.3 x1, η1 = 200 − 0.4 x0 + 1.5 x1
  REQUIRE(b.size() == 12);
  CHECK(b(0) == doctest::Approx(300.0).epsilon(1e-9));
  CHECK(b(1) == doctest::Approx(2.0).epsilon(1e-9));
  CHECK(b(4) == doctest::Approx(0.3).epsilon(1e-9));
  CHECK(b(6) == doctest::Approx(200.0).epsilon(1e-9));
  CHECK(b(7) == doctest::Approx(-0.4).epsilon(1e-9));
  CHECK(b(9) == doctest::Approx(1.5).epsilon(1e-9));
  for (int k : {2, 3, 5, 8, 10, 11}) CHECK(std::fabs(b(k)) < 1e-9);  // no curvature in a linear world
}

TEST_CASE("identify refuses a pipeline whose estimator cannot be identified, naming it") {
  std::string text = kPipeline;
  const std::string from =
      "plugin = \"least_squares\"\ndegrees = [[3, 2], [2, 3]]\nfile = \"b.toml\"\nidentify_amplitude = "
      "10.0\nidentify_duration = 20.0";
  text.replace(text.find(from), from.size(), "plugin = \"broyden\"");
  const auto config = write_pipeline("broyden.toml", text);
  const auto out = config.parent_path() / "x.toml";
  std::filesystem::remove(out);
  host::CommonOptions common;
  common.plugin_paths = {SOFTSERVO_PLUGIN_DIR};
  std::ostringstream err;
  auto* saved = std::cerr.rdbuf(err.rdbuf());
  const int code = host::identify_command(common, config.string(), {}, out.string());
  std::cerr.rdbuf(saved);
  CHECK(code == host::kExitUsage);
  const std::string message = err.str();
  INFO(message);
  CHECK(message.rfind("error: " + config.string() + ":", 0) == 0);  // one error line at the table
  CHECK(message.find("\"broyden\"") != std::string::npos);
  CHECK(message.find("softservo::Identifiable") != std::string::npos);
  CHECK(std::count(message.begin(), message.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(out));
}
