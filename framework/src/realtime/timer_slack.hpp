// Timer slack: how late the kernel may wake a sleeping thread so that it can
// batch wake-ups (prctl PR_SET_TIMERSLACK, per thread, 50 µs by default on
// Linux). For a loop that sleeps to an absolute deadline every period the
// slack is added to every wake-up, so the wall-clock loop asks for 1 ns.
#pragma once

namespace softservo::host::rt {

// The calling thread's timer slack in ns (-1 when it cannot be read).
long timer_slack_ns();

// Sets the calling thread's timer slack to `ns` (> 0) and returns the value
// then in effect, read back (-1 when prctl failed). `ns` = 0 restores the
// thread's default slack (the value it inherited when it was created).
long set_timer_slack_ns(long ns);

}  // namespace softservo::host::rt
