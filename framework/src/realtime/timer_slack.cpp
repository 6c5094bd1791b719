#include "realtime/timer_slack.hpp"

#include <sys/prctl.h>

namespace softservo::host::rt {

long timer_slack_ns() {
  const int v = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  return v < 0 ? -1 : static_cast<long>(v);
}

long set_timer_slack_ns(long ns) {
  if (ns < 0) return -1;
  if (prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(ns), 0, 0, 0) != 0) return -1;
  return timer_slack_ns();
}

}  // namespace softservo::host::rt
