#include "report/gnuplot.hpp"

#include "softservo/error.hpp"
#include "softservo/process.hpp"
#include "util/checked_file.hpp"
#include "util/output_dir.hpp"

#include <fmt/format.h>

#include <cerrno>

#include <sys/stat.h>

namespace softservo::host {

namespace {
// A figure takes gnuplot well under a second; one that takes this long is stuck.
constexpr double kGnuplotTimeoutS = 120.0;

// gnuplot's output as one line: the reason must be on the error's first line.
std::string one_line(const std::string& text) {
  std::string out;
  for (char c : text.substr(0, 300)) {
    if (c == '\n' || c == '\r') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else {
      out += (c >= 0x20 && c < 0x7f) ? c : '?';
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

}  // namespace

void write_figure_data(const std::string& path, const std::string& text) {
  record_output(path);
  write_whole_file(path, text);
}

void run_gnuplot(const std::string& script, const std::string& script_path, const std::string& png_path) {
  write_figure_data(script_path, script);
  record_output(png_path);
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
    throw Error(std::string("cannot start gnuplot: ") + e.what());
  }
  if (!r.exit.success())
    throw Error("gnuplot failed on " + script_path + " (" + r.exit.describe() + "): " + one_line(r.out));
  // pngcairo may end with exit 0 after a write that failed.
  struct stat st {};
  const bool exists = ::stat(png_path.c_str(), &st) == 0;
  if (!exists || st.st_size == 0)
    throw OutputError("cannot write " + png_path + ": gnuplot left it " + (exists ? "empty" : "missing") +
                      " (is the disk full?)" + (r.out.empty() ? "" : ": " + one_line(r.out)));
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
