#include "run/stop.hpp"

namespace softservo::host {

const char* to_string(StopKind k) {
  switch (k) {
    case StopKind::None:
      return "running";
    case StopKind::Converged:
      return "converged";
    case StopKind::Timeout:
      return "timeout";
    case StopKind::Interrupted:
      return "interrupted";
    case StopKind::Fault:
      return "fault";
  }
  return "?";
}

std::string Stop::text() const {
  std::string s = kind == StopKind::Fault ? "fault: " + message : std::string(to_string(kind));
  return note.empty() ? s : s + "; " + note;
}

}  // namespace softservo::host
