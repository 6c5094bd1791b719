#include "util/messages.hpp"

#include "softservo/log_router.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace softservo::host {

namespace {

const Logger& host() {
  static const Logger logger;  // no prefix: the host speaks for itself
  return logger;
}

}  // namespace

void print_error(std::string_view text) { host().write(LogLevel::Error, text); }
void print_warning(std::string_view text) { host().write(LogLevel::Warning, text); }
void print_note(std::string_view text) { host().write(LogLevel::Info, text); }

void print_line(std::string_view line) {
  struct Word {
    std::string_view text;
    LogLevel level;
  };
  for (const Word w : {Word{"error: ", LogLevel::Error}, Word{"warning: ", LogLevel::Warning},
                       Word{"note: ", LogLevel::Info}, Word{"debug: ", LogLevel::Debug}})
    if (line.starts_with(w.text)) return host().write(w.level, line.substr(w.text.size()));
  host().write(LogLevel::Warning, line);
}

void apply_log_options(std::string_view level, bool quiet) {
  if (!level.empty()) {
    if (const auto l = logging::parse_level(level)) {
      logging::set_threshold(*l);
      ::setenv("SOFTSERVO_LOG_LEVEL", std::string(level).c_str(), 1);
    }
    return;
  }
  if (const char* env = std::getenv("SOFTSERVO_LOG_LEVEL"); env && *env && !logging::parse_level(env))
    print_warning(std::string("SOFTSERVO_LOG_LEVEL=") + env +
                  " is not a level (debug, info, warning or error); info is used");
  if (quiet) logging::set_threshold(std::max(logging::threshold(), LogLevel::Warning));
}

}  // namespace softservo::host
