// summary.json's text of a run (docs/architecture.md §6): what
// write_summary() writes, and what the library hands a program that ran in
// memory (softservo::RunResult::summary_json).
#pragma once

#include "run/run_result.hpp"

#include <string>

namespace softservo::host {

std::string summary_json(const RunResult& r);

}  // namespace softservo::host
