// libFuzzer target: the study-file reader (framework/src/sweep/study.cpp):
// the TOML parse with the pipeline file's nesting cap, the [study] and
// [[groups]] keys, the overrides, axes and explicit cases, the seeds, the
// size check before the grid is expanded, and the case ids.
//
// The input is the file's text, read as "fuzz-study.toml" in the current
// directory (the project root under ctest and scripts/fuzz.sh), so that a
// group's `pipeline = "configs/linear_point_2dof.toml"` names a real file.
// Asserted: no memory error or undefined behaviour (the sanitizers), no
// exception but softservo::Error escapes, every error is non-empty and
// starts with the file's name, and the cases a study expands to
// are at most kMaxStudyCases, with distinct ids.
#include "sweep/study.hpp"

#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const softservo::host::Study s = softservo::host::parse_study(text, "fuzz-study.toml");
    require(s.cases.size() <= softservo::host::kMaxStudyCases);
    std::set<std::string> ids;
    for (const auto& c : s.cases) require(ids.insert(c.id).second);
  } catch (const softservo::Error& e) {
    const std::string what = e.what();
    require(!what.empty());
    require(what.rfind("fuzz-study.toml", 0) == 0);
  }
  return 0;
}
