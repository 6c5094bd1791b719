// An observer that speaks through its log channel (softservo/log.hpp), for
// the tests of the channel (tests/unit/test_log_channel.cpp): one info line
// when made, then, from on_cycle — a [loop] call — one warning and one debug
// line at cycle `at`, and `flood` warnings at once at that cycle (more than
// the queue holds, to be dropped and counted).
#include <softservo/plugin.hpp>

namespace {

using namespace softservo;

struct LoggerSettings {
  int at = 0;
  int flood = 0;
  static const SettingsSpec<LoggerSettings>& spec() {
    using S = LoggerSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("at", &S::at).def(std::int64_t{3}).at_least(0).doc("the cycle whose on_cycle logs");
      s.field("flood", &S::flood)
          .def(std::int64_t{0})
          .range(0, 100000)
          .doc("warnings made at once at that cycle, besides the one");
      return s;
    }();
    return spec;
  }
};

class LoggingObserver final : public Observer {
 public:
  explicit LoggingObserver(const Context& ctx) : s_(ctx.params.as<LoggerSettings>()), log_(ctx.log) {
    log_.info("made for m = %d", ctx.task_dim);
  }
  void on_cycle(const ObserverView& v) override {
    if (v.cycle != s_.at) return;
    log_.warning("cycle %ld: t = %.3f s, eta0 = %.2f", v.cycle, v.t, v.eta.size() > 0 ? v.eta(0) : 0.0);
    log_.debug("cycle %ld: a detail", v.cycle);
    for (int i = 0; i < s_.flood; ++i) log_.warning("flood %d", i);
  }

 private:
  LoggerSettings s_;
  Logger log_;
};

}  // namespace

SOFTSERVO_PLUGIN(logging_plugin, softservo::describe<LoggingObserver>("test.logger", "1.0.0",
                                                                      "logs from its constructor and from on_cycle",
                                                                      LoggerSettings::spec()))
