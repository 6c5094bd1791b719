#include "cli/stop_signals.hpp"

#include <softservo/interrupt.hpp>

#include <csignal>

namespace softservo::host {

namespace {

std::atomic<bool> g_received{false};
std::atomic<int> g_signal{0};

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_received.store(true);
  softservo::request_stop();
}

}  // namespace

void install_stop_signal_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

const std::atomic<bool>& stop_signal_received() { return g_received; }

void restore_default_stop_signals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (const int sig = g_signal.load(); sig != 0) std::raise(sig);
}

}  // namespace softservo::host
