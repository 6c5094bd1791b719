#include "world_server.hpp"

#include "util/messages.hpp"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>

namespace softservo::simnode {

namespace {

using Clock = std::chrono::steady_clock;

// One robot's ROS side: the newest command in, the state out.
struct RobotPort {
  host::RobotSlot* slot = nullptr;
  std::vector<std::string> names;  // JointState names
  std::vector<int> linear;         // per coordinate: 0..5 into (linear xyz, angular xyz)
  bool cartesian = false;          // every axis is x, y or z: PoseStamped too
  ros::Subscriber twist_sub, array_sub;
  ros::Publisher state_pub, pose_pub;
  std::mutex mutex;
  Vector u;
  Clock::time_point stamp{};
  Vector applied, x;
  bool held = false;  // the last command was refused: at rest until a new one

  void take(const double* v, int n) {
    std::lock_guard<std::mutex> lock(mutex);
    for (int i = 0; i < u.size(); ++i) u(i) = i < n ? v[i] : 0.0;
    stamp = Clock::now();
    held = false;
  }
};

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

void connect_robot(ros::NodeHandle& nh, const std::string& ns, int index, RobotPort& r) {
  const std::string base = ns + "/robots" + std::to_string(index);
  r.state_pub = nh.advertise<sensor_msgs::JointState>(base + "/state", 8);
  if (r.cartesian) r.pose_pub = nh.advertise<geometry_msgs::PoseStamped>(base + "/pose", 8);
  r.twist_sub = nh.subscribe<geometry_msgs::TwistStamped>(
      base + "/cmd_twist", 8,
      [&r](const geometry_msgs::TwistStamped::ConstPtr& m) {
        const double all[6] = {m->twist.linear.x,  m->twist.linear.y,  m->twist.linear.z,
                               m->twist.angular.x, m->twist.angular.y, m->twist.angular.z};
        std::vector<double> v;
        for (int k : r.linear) v.push_back(k >= 0 ? all[k] : 0.0);
        r.take(v.data(), static_cast<int>(v.size()));
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  r.array_sub = nh.subscribe<std_msgs::Float64MultiArray>(
      base + "/command", 8,
      [&r](const std_msgs::Float64MultiArray::ConstPtr& m) {
        r.take(m->data.data(), static_cast<int>(m->data.size()));
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
}

// Applies each robot's command (zero when stale or held) over dt.
void command_robots(std::vector<std::unique_ptr<RobotPort>>& ports, double dt, double command_timeout) {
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
      host::print_warning("softservo-sim-node: " + r->slot->table + " refused a command: " + st.message() +
                          "; held at rest");
      r->slot->robot->stop();
      std::lock_guard<std::mutex> lock(r->mutex);
      r->held = true;
      r->applied.setZero();
    }
  }
}

void publish_states(std::vector<std::unique_ptr<RobotPort>>& ports) {
  const ros::Time now = ros::Time::now();
  for (auto& r : ports) {
    r->slot->robot->read(r->x);
    sensor_msgs::JointState js;
    js.header.stamp = now;
    js.name = r->names;
    js.position.assign(r->x.data(), r->x.data() + r->x.size());
    js.velocity.assign(r->applied.data(), r->applied.data() + r->applied.size());
    r->state_pub.publish(js);
    if (!r->cartesian) continue;
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = now;
    pose.header.frame_id = "world";
    pose.pose.orientation.w = 1.0;
    double* xyz[3] = {&pose.pose.position.x, &pose.pose.position.y, &pose.pose.position.z};
    for (int i = 0; i < r->x.size(); ++i) *xyz[r->linear[static_cast<std::size_t>(i)]] = r->x(i);
    r->pose_pub.publish(pose);
  }
}

// --track: the file's tracker on the node's own frames, published as points.
struct PointsPort {
  ros::Publisher pub;
  PointSet s;
  bool started = false;

  void publish(host::Pipeline& p, const Frame& frame, const std_msgs::Header& h, VectorCRef x) {
    if (!started) {
      p.tracker->init(&frame, TrackContext{frame.t, x}, s);
      started = true;
    } else {
      p.tracker->track(&frame, TrackContext{frame.t, x}, s);
    }
    geometry_msgs::PolygonStamped m;
    m.header = h;
    for (int j = 0; j < s.size(); ++j) {
      geometry_msgs::Point32 q;
      const bool ok = s.valid[static_cast<std::size_t>(j)] != 0;
      q.x = ok ? static_cast<float>(s.uv(2 * j)) : std::nanf("");
      q.y = ok ? static_cast<float>(s.uv(2 * j + 1)) : std::nanf("");
      m.polygon.points.push_back(q);
    }
    pub.publish(m);
  }
};

Vector stacked_x(host::Pipeline& p, const std::vector<std::unique_ptr<RobotPort>>& ports) {
  Vector x = Vector::Zero(p.m);
  for (const auto& r : ports) x.segment(r->slot->offset, r->slot->dof) = r->x;
  return x;
}

}  // namespace

int serve(host::Pipeline& p, const ServerOptions& opt, const std::atomic<bool>& quit, int argc, char** argv) {
  ros::init(argc, argv, "softservo_sim", ros::init_options::NoSigintHandler);
  if (!ros::master::check()) {
    host::print_error("softservo-sim-node: no ROS master at " + ros::master::getURI() +
                      " (start roscore, or set ROS_MASTER_URI)");
    return 2;
  }
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  std::vector<std::unique_ptr<RobotPort>> ports;
  try {
    if (p.camera) p.camera->start();
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      auto r = std::make_unique<RobotPort>();
      r->slot = &p.robots[i];
      r->slot->robot->start();
      const int dof = r->slot->dof;
      r->u = r->applied = r->x = Vector::Zero(dof);
      map_axes(*r, i < opt.axes.size() ? opt.axes[i] : std::vector<std::string>{}, dof);
      connect_robot(nh, opt.ns, static_cast<int>(i), *r);
      ports.push_back(std::move(r));
    }
    if (p.world) p.world->start();
  } catch (const std::exception& e) {
    host::print_error(std::string("softservo-sim-node: ") + e.what());
    return 2;
  }
  image_transport::ImageTransport it(nh);
  image_transport::Publisher image_pub;
  if (p.camera) image_pub = it.advertise(opt.ns + "/camera/image", 2);
  PointsPort points;
  const bool track = opt.track && p.camera;
  if (track) points.pub = nh.advertise<geometry_msgs::PolygonStamped>(opt.ns + "/points", 4);
  std::cout << "softservo-sim-node: serving " << ports.size() << " robot(s)" << (p.camera ? " and a camera" : "")
            << (track ? " and its tracked points" : "") << " on " << opt.ns << " (master " << ros::master::getURI()
            << ")" << std::endl;

  const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.period));
  auto next = Clock::now(), last = next;
  double t = 0.0;
  Frame frame;
  std::int64_t published = -1;
  int exit_code = 0;
  while (!quit.load() && ros::ok()) {
    const auto now = Clock::now();
    // Wall time: the step is the time that really passed, capped so a stall
    // (a slow solve) slows the world down instead of making it jump.
    const double dt = std::min(std::chrono::duration<double>(now - last).count(), 5 * opt.period);
    last = now;
    if (dt > 0) {
      command_robots(ports, dt, opt.command_timeout);
      if (p.world)
        if (const Status st = p.world->advance(t, dt); !st) {
          host::print_error("softservo-sim-node: world: " + st.message());
          exit_code = 1;
          break;
        }
      t += dt;
    }
    if (p.camera && p.camera->grab(t, frame) && frame.index != published) {
      std_msgs::Header h;
      h.stamp = ros::Time::now();
      h.frame_id = "camera";
      h.seq = static_cast<std::uint32_t>(frame.index);
      image_pub.publish(
          cv_bridge::CvImage(h, frame.image.channels() == 1 ? "mono8" : "bgr8", frame.image).toImageMsg());
      published = frame.index;
      if (track) {
        try {
          points.publish(p, frame, h, stacked_x(p, ports));
        } catch (const std::exception& e) {  // init: e.g. not the markers it expects
          host::print_error(std::string("softservo-sim-node: --track: ") + e.what());
          exit_code = 2;
          break;
        }
      }
    }
    publish_states(ports);
    next += step;
    if (next < Clock::now()) next = Clock::now();  // behind: do not try to catch up
    std::this_thread::sleep_until(next);
  }
  for (auto& r : ports) r->slot->robot->stop();
  std::cout << "softservo-sim-node: stopped at t = " << t << " s" << std::endl;
  spinner.stop();
  ros::shutdown();
  return exit_code;
}

}  // namespace softservo::simnode
