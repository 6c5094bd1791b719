#include "sweep/progress_bar.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace softservo::host {

namespace {
std::string duration(double s) {
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, t / 60 % 60);
  return fmt::format("{}m{:02}s", t / 60, t % 60);
}
}  // namespace

ProgressBar::ProgressBar(int total, bool enabled, std::FILE* out)
    : total_(total), enabled_(enabled), out_(out), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(int done, int converged, int failed, int ran) {
  if (!enabled_) return;
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int left = total_ - done;
  const std::string eta = left == 0 ? "done" : ran > 0 ? "ETA " + duration(elapsed * left / ran) : "ETA ?";
  fmt::print(out_, "\r[{}{}] {}/{}  converged {}  failed {}  {}\033[K", std::string(filled, '#'),
             std::string(kWidth - filled, '.'), done, total_, converged, failed, eta);
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (!enabled_) return;
  fmt::print(out_, "\n");
  std::fflush(out_);
}

}  // namespace softservo::host
