// Whether a process has installed its own SIGINT handler yet: the SigCgt
// mask of /proc/PID/status. Lets a test or benchmark signal a process at
// the earliest moment it can handle it, without guessing a delay.
#pragma once

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/types.h>

namespace softservo::testing {

// After fork() and before exec() a child still has its parent's handlers:
// `exe` (the program it must be running) tells the two apart.
inline bool catches_signal(pid_t pid, int sig, const std::string& exe) {
  std::error_code ec;
  const auto running = std::filesystem::read_symlink("/proc/" + std::to_string(pid) + "/exe", ec);
  if (ec || running != std::filesystem::weakly_canonical(exe, ec)) return false;
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1u;
  return false;
}

}  // namespace softservo::testing
