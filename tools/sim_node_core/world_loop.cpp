#include "world_loop.hpp"

#include "util/messages.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

namespace softservo::sim_node {

namespace {

using Clock = std::chrono::steady_clock;

double wall_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

void map_axes(RobotPort& r, const std::vector<std::string>& axes, int dof) {
  static const char* kNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
  r.cartesian = static_cast<int>(axes.size()) == dof;
  for (int i = 0; i < dof; ++i) {
    const std::string name =
        i < static_cast<int>(axes.size()) ? axes[static_cast<std::size_t>(i)] : "q" + std::to_string(i);
    r.names.push_back(name);
    int k = i < 6 ? i : -1;
    for (int j = 0; j < 6; ++j)
      if (name == kNames[j]) k = j;
    r.cartesian = r.cartesian && (name == "x" || name == "y" || name == "z");
    r.linear.push_back(k);
  }
}

// Applies each robot's command (zero when stale or held) over dt.
void command_robots(std::vector<std::unique_ptr<RobotPort>>& ports, double dt, double command_timeout,
                    const char* program) {
  const auto now = Clock::now();
  for (auto& r : ports) {
    {
      std::lock_guard<std::mutex> lock(r->mutex);
      const bool fresh = !r->held && std::chrono::duration<double>(now - r->stamp).count() <= command_timeout;
      if (fresh)
        r->applied = r->u;
      else
        r->applied.setZero();
    }
    const Status st = r->slot->robot->command(r->applied, dt);
    if (!st) {
      host::print_warning(std::string(program) + ": " + r->slot->table + " refused a command: " + st.message() +
                          "; held at rest");
      r->slot->robot->stop();
      std::lock_guard<std::mutex> lock(r->mutex);
      r->held = true;
      r->applied.setZero();
    }
  }
}

Vector stacked_x(host::Pipeline& p, const std::vector<std::unique_ptr<RobotPort>>& ports) {
  Vector x = Vector::Zero(p.m);
  for (const auto& r : ports) x.segment(r->slot->offset, r->slot->dof) = r->x;
  return x;
}

}  // namespace

WorldPorts::~WorldPorts() = default;

void RobotPort::take(const double* v, int n) {
  std::lock_guard<std::mutex> lock(mutex);
  for (int i = 0; i < u.size(); ++i) u(i) = i < n ? v[i] : 0.0;
  stamp = Clock::now();
  held = false;
}

void RobotPort::take_twist(const double twist[6]) {
  double v[64];
  const int n = std::min<int>(static_cast<int>(linear.size()), 64);
  for (int i = 0; i < n; ++i)
    v[i] = linear[static_cast<std::size_t>(i)] >= 0 ? twist[linear[static_cast<std::size_t>(i)]] : 0.0;
  take(v, n);
}

std::vector<std::unique_ptr<RobotPort>> make_ports(host::Pipeline& p, const ServerOptions& opt) {
  std::vector<std::unique_ptr<RobotPort>> ports;
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    auto r = std::make_unique<RobotPort>();
    r->slot = &p.robots[i];
    r->index = static_cast<int>(i);
    r->slot->robot->start();
    const int dof = r->slot->dof;
    r->u = r->applied = r->x = Vector::Zero(dof);
    map_axes(*r, i < opt.axes.size() ? opt.axes[i] : std::vector<std::string>{}, dof);
    ports.push_back(std::move(r));
  }
  return ports;
}

int run_world(host::Pipeline& p, const ServerOptions& opt, std::vector<std::unique_ptr<RobotPort>>& robots,
              WorldPorts& ports, const std::atomic<bool>& quit, const char* program) {
  try {
    if (p.camera) p.camera->start();
    if (p.world) p.world->start();
  } catch (const std::exception& e) {
    host::print_error(std::string(program) + ": " + e.what());
    return 2;
  }
  const bool track = opt.track && p.camera;
  const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.period));
  auto next = Clock::now(), last = next;
  double t = 0.0;
  Frame frame;
  PointSet points;
  bool tracking = false;
  std::int64_t published = -1;
  int exit_code = 0;
  while (!quit.load() && ports.ok()) {
    const auto now = Clock::now();
    // Wall time: the step is the time that really passed, capped so a stall
    // (a slow solve) slows the world down instead of making it jump.
    const double dt = std::min(std::chrono::duration<double>(now - last).count(), 5 * opt.period);
    last = now;
    if (dt > 0) {
      command_robots(robots, dt, opt.command_timeout, program);
      if (p.world)
        if (const Status st = p.world->advance(t, dt); !st) {
          host::print_error(std::string(program) + ": world: " + st.message());
          exit_code = 1;
          break;
        }
      t += dt;
    }
    if (p.camera && p.camera->grab(t, frame) && frame.index != published) {
      const double stamp = wall_now();
      ports.publish_frame(frame, stamp);
      published = frame.index;
      if (track) {
        try {
          const TrackContext ctx{frame.t, stacked_x(p, robots)};
          if (!tracking)
            p.tracker->init(&frame, ctx, points);
          else
            p.tracker->track(&frame, ctx, points);
          tracking = true;
        } catch (const std::exception& e) {  // init: e.g. not the markers it expects
          host::print_error(std::string(program) + ": --track: " + e.what());
          exit_code = 2;
          break;
        }
        ports.publish_points(points, stamp);
      }
    }
    const double stamp = wall_now();
    for (auto& r : robots) {
      r->slot->robot->read(r->x);
      ports.publish_state(*r, stamp);
    }
    next += step;
    if (next < Clock::now()) next = Clock::now();  // behind: do not try to catch up
    std::this_thread::sleep_until(next);
  }
  for (auto& r : robots) r->slot->robot->stop();
  std::cout << program << ": stopped at t = " << t << " s" << std::endl;
  return exit_code;
}

}  // namespace softservo::sim_node
