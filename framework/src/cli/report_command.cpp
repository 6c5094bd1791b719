// `softservo report RUN_DIR... --out DIR`.
#include "cli/commands.hpp"
#include "report/report.hpp"
#include "util/messages.hpp"
#include "util/output_dir.hpp"

#include <iostream>

namespace softservo::host {

int report_command(const std::vector<std::string>& runs, const std::string& out, bool force) {
  try {
    const std::string dir = out.empty() ? (runs.size() == 1 ? runs.front() + "/report" : "report") : out;
    prepare_output_dir(dir, report_layout(), force);
    std::cout << "report: " << write_report(runs, dir) << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host
