// A robot that dies on purpose, for the tests of `softservo sweep`: it moves
// like `mock` (x integrates u) until `die_at` seconds of commanded time, then
// its process is killed (SIGKILL, as the OOM killer would), aborts (SIGABRT)
// or hangs forever inside command() — the crash and the hang a study must
// record as failures without stopping.
#include <softservo/plugin.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

namespace {

using namespace softservo;

struct DyingSettings {
  int dof = 0;
  double die_at = 0.0;
  std::string how;
  static const SettingsSpec<DyingSettings>& spec() {
    using S = DyingSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("dof", &S::dof).def(std::int64_t{2}).range(1, 12).doc("task coordinates");
      s.field("die_at", &S::die_at).def(0.2).at_least(0.0).unit("s").doc("commanded time at which it dies");
      s.field("how", &S::how).def("kill").one_of({"kill", "abort", "hang"}).doc("how it dies");
      return s;
    }();
    return spec;
  }
};

class DyingRobot final : public Robot {
 public:
  explicit DyingRobot(const Context& ctx) : DyingRobot(ctx.params.as<DyingSettings>()) {}
  explicit DyingRobot(const DyingSettings& s) : x_(Vector::Zero(s.dof)), die_at_(s.die_at), how_(s.how) {}
  int dof() const override { return static_cast<int>(x_.size()); }
  void start() override {}
  void read(VectorRef x) override { x = x_; }
  Status command(VectorCRef u, double dt) override {
    if (t_ >= die_at_) die();
    if (!u.allFinite()) return Status::fault("non-finite command refused");
    x_ += u * dt;
    t_ += dt;
    return Status::ok();
  }
  Status stop() override { return Status::ok(); }
  double max_velocity() const override { return 1e9; }

 private:
  [[noreturn]] void die() const {
    if (how_ == "abort") std::abort();
    if (how_ == "hang")
      while (true) std::this_thread::sleep_for(std::chrono::seconds(1));
    std::raise(SIGKILL);
    std::abort();
  }
  Vector x_;
  double die_at_, t_ = 0.0;
  std::string how_;
};

}  // namespace

SOFTSERVO_PLUGIN(dying_robot_plugin,
                 softservo::describe<DyingRobot>("test.dying", "1.0.0",
                                                 "test robot that is killed, aborts or hangs mid-run",
                                                 DyingSettings::spec()))
