#include "report/gnuplot.hpp"

#include "softservo/error.hpp"
#include "softservo/process.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <fstream>

namespace softservo::host {

namespace {
// A figure takes gnuplot well under a second; one that takes this long is stuck.
constexpr double kGnuplotTimeoutS = 120.0;
}  // namespace

void run_gnuplot(const std::string& script, const std::string& script_path) {
  {
    std::ofstream out(script_path);
    if (!out) throw Error("cannot write " + script_path);
    out << script;
  }
  // The script's path as one argument, no shell: any character a directory
  // name may hold (a quote, a space, a `$`) reaches gnuplot as it is.
  ChildOptions opt;
  opt.out = ChildStream::capture;
  opt.err = ChildStream::to_stdout;
  opt.timeout_s = kGnuplotTimeoutS;
  opt.capture_limit = 64 << 10;
  ProcessResult r;
  try {
    // A relative path that starts with '-' would read as an option.
    r = run_process({"gnuplot", script_path.rfind('-', 0) == 0 ? "./" + script_path : script_path}, opt);
  } catch (const SpawnError& e) {
    if (e.error_number() == ENOENT) throw Error("gnuplot is not installed (apt-get install gnuplot-nox)");
    throw Error(e.what());
  }
  if (!r.exit.success())
    throw Error("gnuplot failed on " + script_path + " (" + r.exit.describe() + "): " + r.out.substr(0, 300));
}

std::string png_header(int w, int h, const std::string& png) {
  return fmt::format(
      "set terminal pngcairo size {},{} enhanced font 'DejaVu Sans,11'\n"
      "set output '{}'\n"
      "set grid lc rgb '#dddddd'\n",
      w, h, gnuplot_quote(png));
}

std::string gnuplot_quote(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '\'' ? std::string("''") : std::string(1, c));
  return out;
}

}  // namespace softservo::host
