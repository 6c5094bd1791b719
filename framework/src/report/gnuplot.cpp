#include "report/gnuplot.hpp"

#include "softservo/error.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>

#include <sys/wait.h>

namespace softservo::host {

void run_gnuplot(const std::string& script, const std::string& script_path) {
  {
    std::ofstream out(script_path);
    if (!out) throw Error("cannot write " + script_path);
    out << script;
  }
  const std::string cmd = "gnuplot '" + script_path + "' 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw Error("cannot run gnuplot");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = pclose(pipe);
  if (status != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw Error("gnuplot is not installed (apt-get install gnuplot-nox)");
    throw Error("gnuplot failed on " + script_path + ": " + output.substr(0, 300));
  }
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
