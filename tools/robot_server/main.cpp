// softservo-robot-server — the reference server of the softservo robot
// protocol (docs/robot-protocol.md): a simulated velocity-controlled arm
// whose task coordinates integrate the commanded velocity in real time,
// with a velocity limit (commands above it are refused), an acceleration
// limit (the velocity ramps), a workspace box (axes stop at its faces) and a
// watchdog (no VELOCITY for N periods: the arm stops). A client that sends
// no HELLO within --handshake-timeout, or no complete message for
// --timeout, or leaves more than --timeout's worth of STATEs unread, is
// dropped.
//
// It listens on 127.0.0.1 unless another address is given explicitly with
// --host, or on a UNIX socket with --socket PATH. One client at a time; a
// client that disconnects, or sends nothing for --timeout seconds, leaves
// the arm at rest.
//
//   softservo-robot-server [--host 127.0.0.1] [--port 30100 | 0 = any free]
//       [--socket PATH] [--dof 2] [--period 0.004] [--max-velocity V]
//       [--max-acceleration A] [--initial x0,x1,..] [--limit L]
//       [--timeout 1.0] [--handshake-timeout 1.0] [--once] [--report]
//       [--die-after S] [--hang-after S] [--late S] [--lag S]
//
// It is also the reference fake peer of `softservo conformance --peer`:
// strict where a robot must be (STOP is obeyed at once, commands over the
// limits are refused, a silent client is dropped) and, on request,
// adversarial: --die-after S kills itself (SIGKILL) S s after a HELLO,
// --hang-after S goes silent (connected, reading and sending nothing),
// --late S answers the HELLO S s late, --lag S sends a STATE only every S s.
// --report prints `command u0 u1 ...` for each VELOCITY applied and `stop`
// for each STOP on stdout (what the conformance check quiet-after-stop
// reads).
//
// Every option is checked (limits > 0, whole numbers where counts are
// meant, every --initial field a number inside --limit); a bad one is one
// "error:" line and exit 2.
//
// Prints "softservo-robot-server: listening on HOST:PORT" on stdout once it
// accepts connections (the driver reads it when it spawns the server).
#include <softservo/robot_protocol.hpp>

#include <arpa/inet.h>
#include <linux/sockios.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/un.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace rp = softservo::robot_protocol;

namespace {

struct Options {
  std::string host = "127.0.0.1";
  int port = rp::kDefaultPort;
  int dof = 2;
  double period = 0.004;
  double max_velocity = std::numeric_limits<double>::infinity();
  double max_acceleration = std::numeric_limits<double>::infinity();
  double limit = std::numeric_limits<double>::infinity();  // |x_i| <= limit
  std::vector<double> initial;
  double timeout = 1.0;            // s without a complete message after HELLO
  double handshake_timeout = 1.0;  // s from connecting to a complete HELLO
  bool once = false;
  std::string socket_path;                                    // a UNIX socket instead of TCP
  bool report = false;                                        // `command ...` / `stop` lines on stdout
  double die_after = -1, hang_after = -1, late = 0, lag = 0;  // adversarial modes (< 0 / 0: off)
  // A client that does not take its STATE within one period (a full socket
  // buffer) is dropped instead of stalling the arm's clock.
  int send_timeout_ms() const { return std::max(1, static_cast<int>(period * 1000)); }
  // A client may leave at most --timeout's worth of STATEs unread in the
  // server's send queue (at least 4). The queue, not a full buffer, is the
  // test: Linux grows a socket's send buffer to megabytes, which at one
  // STATE per period takes minutes to fill.
  int max_unread_bytes() const {
    const double states = std::max(4.0, std::ceil(timeout / period));
    return static_cast<int>(std::min(states, 1e6) * static_cast<double>(rp::kHeaderBytes + 8 * (dof + 1)));
  }
};

volatile sig_atomic_t g_quit = 0;
extern "C" void on_signal(int) { g_quit = 1; }

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "error: softservo-robot-server: %s (see docs/robot-protocol.md)\n", why.c_str());
  std::exit(2);
}

// A finite number, the whole text of `s`.
double number(const std::string& s, const std::string& name) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || !end || *end || errno == ERANGE || !std::isfinite(v))
    usage("bad number for " + name + ": '" + s + "'");
  return v;
}

// A whole number in [lo, hi] (2.7, 1e3 or 0x10 are refused, not rounded).
int integer(const std::string& s, const std::string& name, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || !end || *end || errno == ERANGE || v < lo || v > hi)
    usage(name + " must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + s +
          "'");
  return static_cast<int>(v);
}

// A number > 0 (a limit); `inf` is the default and may not be written out.
double positive(const std::string& s, const std::string& name) {
  const double v = number(s, name);
  if (!(v > 0)) usage(name + " must be > 0, got '" + s + "'");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  bool have_initial = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage("missing value after " + a);
      return argv[++i];
    };
    if (a == "--host")
      o.host = value();
    else if (a == "--port")
      o.port = integer(value(), "--port", 0, 65535);
    else if (a == "--dof")
      o.dof = integer(value(), "--dof", 1, rp::kMaxDof);
    else if (a == "--period")
      o.period = number(value(), "--period");
    else if (a == "--max-velocity")
      o.max_velocity = positive(value(), "--max-velocity");
    else if (a == "--max-acceleration")
      o.max_acceleration = positive(value(), "--max-acceleration");
    else if (a == "--limit")
      o.limit = positive(value(), "--limit");
    else if (a == "--timeout")
      o.timeout = number(value(), "--timeout");
    else if (a == "--handshake-timeout")
      o.handshake_timeout = number(value(), "--handshake-timeout");
    else if (a == "--once")
      o.once = true;
    else if (a == "--socket")
      o.socket_path = value();
    else if (a == "--report")
      o.report = true;
    else if (a == "--die-after")
      o.die_after = number(value(), "--die-after");
    else if (a == "--hang-after")
      o.hang_after = number(value(), "--hang-after");
    else if (a == "--late")
      o.late = number(value(), "--late");
    else if (a == "--lag")
      o.lag = number(value(), "--lag");
    else if (a == "--initial") {
      // Every field is a number: "," or "1,,2" is an error, not zeros.
      const std::string s = value();
      have_initial = true;
      o.initial.clear();
      std::size_t start = 0;
      for (;;) {
        const auto comma = s.find(',', start);
        o.initial.push_back(number(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start),
                                   "a field of --initial '" + s + "'"));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    } else
      usage("unknown option " + a);
  }
  if (!(o.period > 0 && o.period <= rp::kMaxHelloPeriod)) usage("--period must be in (0, 1] s");
  if (!(o.timeout > 0 && o.timeout <= 3600)) usage("--timeout must be in (0, 3600] s");
  if (!(o.handshake_timeout > 0 && o.handshake_timeout <= 3600)) usage("--handshake-timeout must be in (0, 3600] s");
  for (double t : {o.late, o.lag})
    if (!(t >= 0 && t <= 3600)) usage("--late and --lag must be in [0, 3600] s");
  if (o.socket_path.size() >= sizeof(sockaddr_un{}.sun_path)) usage("--socket path too long");
  if (have_initial && o.initial.size() != 1 && static_cast<int>(o.initial.size()) != o.dof)
    usage("--initial needs 1 or dof values");
  for (double x0 : o.initial)
    if (std::abs(x0) > o.limit) usage("--initial puts the arm outside --limit");
  return o;
}

double now_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The simulated arm: x integrates v; v ramps towards the command.
struct Arm {
  std::vector<double> x, v, cmd;
  std::uint32_t flags = 0;
  std::uint32_t applied_seq = 0;

  void stop() {
    std::fill(v.begin(), v.end(), 0.0);
    std::fill(cmd.begin(), cmd.end(), 0.0);
    flags &= ~rp::kMoving;
  }
  void step(const Options& o, double dt) {
    flags &= ~(rp::kMoving | rp::kAtLimit);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double dv_max = o.max_acceleration * dt;
      v[i] += std::clamp(cmd[i] - v[i], -dv_max, dv_max);
      x[i] += v[i] * dt;
      if (std::abs(x[i]) >= o.limit) {
        x[i] = std::clamp(x[i], -o.limit, o.limit);
        v[i] = cmd[i] = 0.0;
        flags |= rp::kAtLimit;
      }
      if (v[i] != 0.0 || cmd[i] != 0.0) flags |= rp::kMoving;
    }
  }
};

struct Client {
  int fd = -1;
  rp::Decoder decoder;
  std::uint32_t seq = 0;
  bool hello = false;
  int watchdog_periods = 5;
  long idle_periods = 0;  // periods since the last VELOCITY
  double connected_at = 0.0;
  double last_message = 0.0;  // time of the last *complete* message: dribbled bytes do not count
  double hello_at = -1.0;     // time of its HELLO (the adversarial modes count from it)
  double last_state = 0.0;    // time of the last STATE sent
};

bool send(Client& c, rp::MsgType type, const Arm& arm, const Options& o) {
  rp::Message m;
  m.h.type = static_cast<std::uint16_t>(type);
  m.h.seq = ++c.seq;
  m.h.ack = arm.applied_seq;
  std::size_t n = 0;
  if (type == rp::MsgType::State || type == rp::MsgType::Stopped) {
    for (double xi : arm.x) m.v[n++] = xi;
    m.v[n++] = static_cast<double>(arm.flags);
  }
  m.h.count = static_cast<std::uint16_t>(n);
  return rp::send_message(c.fd, m, o.send_timeout_ms());
}

// Bytes sent to the client that it has not yet taken (the socket's send
// queue: not acknowledged by the client's kernel, whose receive buffer is
// full when the client does not read). 0 when it cannot be known.
int unread_bytes(const Client& c) {
  int queued = 0;
  return ::ioctl(c.fd, SIOCOUTQ, &queued) == 0 ? queued : 0;
}

void close_client(Client& c, Arm& arm, const char* why) {
  if (c.fd >= 0) {
    ::close(c.fd);
    std::fprintf(stderr, "softservo-robot-server: client gone (%s); arm at rest\n", why);
  }
  c = Client{};
  arm.stop();
}

void error_and_close(Client& c, Arm& arm, rp::ErrorCode code, const char* why) {
  rp::Message m;
  m.h.type = static_cast<std::uint16_t>(rp::MsgType::Error);
  m.h.seq = ++c.seq;
  m.h.count = 1;
  m.v[0] = code;
  rp::send_message(c.fd, m, 10);
  close_client(c, arm, why);
}

// Handles one message; false when the client must go. Anything out of
// protocol (before HELLO, a second HELLO, a server-only type, values where
// none belong) is ERROR 2; only a VELOCITY of the wrong size or value is a
// refusal the client may recover from.
bool handle(Client& c, Arm& arm, const Options& o, const rp::Message& m) {
  const int dof = static_cast<int>(arm.x.size());
  if (!c.hello && m.type() != rp::MsgType::Hello) {
    error_and_close(c, arm, rp::kBadHello, "message before HELLO");
    return false;
  }
  switch (m.type()) {
    case rp::MsgType::Hello: {
      if (c.hello) {
        error_and_close(c, arm, rp::kBadHello, "a second HELLO");
        return false;
      }
      if (const std::uint32_t code = rp::check_hello(m, dof)) {
        error_and_close(c, arm, static_cast<rp::ErrorCode>(code),
                        code == rp::kBadDof ? "HELLO with another dof" : "HELLO with unsafe or malformed values");
        return false;
      }
      c.hello = true;
      c.hello_at = now_s();
      c.watchdog_periods = static_cast<int>(m.v[1]);
      if (o.late > 0) {
        const timespec late{static_cast<time_t>(o.late), static_cast<long>((o.late - std::floor(o.late)) * 1e9)};
        nanosleep(&late, nullptr);  // --late: the answer comes late
      }
      rp::Message w;
      w.h.type = static_cast<std::uint16_t>(rp::MsgType::Welcome);
      w.h.seq = ++c.seq;
      std::size_t n = 0;
      w.v[n++] = dof;
      w.v[n++] = o.max_velocity;
      w.v[n++] = o.max_acceleration;
      for (double xi : arm.x) w.v[n++] = xi;
      w.h.count = static_cast<std::uint16_t>(n);
      return rp::send_message(c.fd, w, o.send_timeout_ms());
    }
    case rp::MsgType::Velocity: {
      bool ok = m.h.count == dof;
      for (int i = 0; ok && i < dof; ++i) ok = std::isfinite(m.v[i]) && std::abs(m.v[i]) <= o.max_velocity;
      if (!ok) {
        arm.stop();
        arm.flags |= rp::kRefused;
        return true;
      }
      for (int i = 0; i < dof; ++i) arm.cmd[i] = m.v[i];
      if (o.report) {
        std::printf("command");
        for (int i = 0; i < dof; ++i) std::printf(" %.17g", m.v[i]);
        std::printf("\n");
        std::fflush(stdout);
      }
      arm.flags &= ~(rp::kRefused | rp::kWatchdog);
      arm.applied_seq = m.h.seq;
      c.idle_periods = 0;
      return true;
    }
    case rp::MsgType::Stop:
      if (m.h.count != 0) break;
      arm.stop();
      if (o.report) {
        std::printf("stop\n");
        std::fflush(stdout);
      }
      return send(c, rp::MsgType::Stopped, arm, o);
    case rp::MsgType::Heartbeat:
      if (m.h.count != 0) break;
      return true;
    default:
      break;
  }
  error_and_close(c, arm, rp::kBadHello, "message out of protocol");
  return false;
}

// The listening socket on HOST:PORT, announced on stdout; -1 on failure.
int listen_tcp(const Options& o) {
  const int lfd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  int one = 1;
  setsockopt(lfd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(o.port));
  if (inet_pton(AF_INET, o.host.c_str(), &addr.sin_addr) != 1) usage("--host must be an IPv4 address");
  if (::bind(lfd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(lfd, 1) != 0) {
    std::fprintf(stderr, "softservo-robot-server: cannot listen on %s:%d: %s\n", o.host.c_str(), o.port,
                 std::strerror(errno));
    return -1;
  }
  socklen_t len = sizeof addr;
  getsockname(lfd, reinterpret_cast<sockaddr*>(&addr), &len);
  std::printf("softservo-robot-server: listening on %s:%d\n", o.host.c_str(), ntohs(addr.sin_port));
  std::fflush(stdout);
  return lfd;
}

// The listening UNIX socket at --socket (a stale socket file replaced),
// announced on stdout; -1 on failure.
int listen_unix(const Options& o) {
  const int lfd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, o.socket_path.c_str(), o.socket_path.size() + 1);
  ::unlink(o.socket_path.c_str());
  if (::bind(lfd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(lfd, 1) != 0) {
    std::fprintf(stderr, "softservo-robot-server: cannot listen on %s: %s\n", o.socket_path.c_str(),
                 std::strerror(errno));
    return -1;
  }
  std::printf("softservo-robot-server: listening on %s\n", o.socket_path.c_str());
  std::fflush(stdout);
  return lfd;
}

// --die-after and --hang-after, counted from the client's HELLO.
void play_adversary(const Options& o, const Client& c, double now) {
  if (c.hello_at < 0) return;
  if (o.die_after >= 0 && now - c.hello_at > o.die_after) std::raise(SIGKILL);
  if (o.hang_after >= 0 && now - c.hello_at > o.hang_after) {
    std::fprintf(stderr, "softservo-robot-server: --hang-after: silent from now on\n");
    while (!g_quit) pause();  // connected, reading and sending nothing, until SIGTERM / SIGINT
    std::exit(0);
  }
}

// The arm at rest at --initial (one value for every axis, or one each).
Arm initial_arm(const Options& o) {
  Arm arm;
  arm.x.assign(static_cast<std::size_t>(o.dof), 0.0);
  for (int i = 0; i < o.dof; ++i)
    if (!o.initial.empty()) arm.x[i] = o.initial.size() == 1 ? o.initial[0] : o.initial[i];
  arm.v.assign(arm.x.size(), 0.0);
  arm.cmd.assign(arm.x.size(), 0.0);
  return arm;
}

// Reads what the client sent and handles each message; false when the
// client is gone (it hung up, or was closed for what it sent).
bool read_client(Client& c, Arm& arm, const Options& o) {
  // A bounded number of reads per wake-up: a client that floods the
  // socket cannot keep the arm's clock from ticking.
  for (int reads = 0; reads < 16; ++reads) {
    const ssize_t k = rp::receive_available(c.fd, c.decoder);
    if (k == -2) break;
    if (k <= 0) {
      close_client(c, arm, k == 0 ? "disconnected" : std::strerror(errno));
      return false;
    }
    bool alive = true;
    rp::Message m;
    rp::Decoder::Result r;
    while (alive && (r = c.decoder.next(m)) == rp::Decoder::Result::Message) {
      c.last_message = now_s();
      alive = handle(c, arm, o, m);
    }
    if (!alive) return false;
    if (r == rp::Decoder::Result::Bad) {
      error_and_close(c, arm, rp::kBadMagic, "bad framing");
      return false;
    }
    if (r == rp::Decoder::Result::TooLong) {
      error_and_close(c, arm, rp::kTooLong, "message longer than 64 values");
      return false;
    }
  }
  return true;
}

// Takes a new connection when the one client slot is free (and refuses it
// otherwise); true when a client was taken.
bool accept_client(int lfd, Client& c, const Options& o) {
  const int nfd = ::accept4(lfd, nullptr, nullptr, SOCK_CLOEXEC);
  if (nfd < 0) return false;
  if (c.fd >= 0) {
    ::close(nfd);  // one client at a time
    return false;
  }
  int one = 1;
  if (o.socket_path.empty()) setsockopt(nfd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  c = Client{};
  c.fd = nfd;
  c.connected_at = c.last_message = now_s();
  return true;
}

// The client's side of one tick: the handshake's deadline, the watchdog,
// the timeouts, and the STATE it is due.
void tick_client(Client& c, Arm& arm, const Options& o, double now) {
  if (c.fd >= 0 && !c.hello && now - c.connected_at > o.handshake_timeout) {
    // Connected but no complete HELLO (silent, or dribbling bytes): the
    // one client slot must not be held forever.
    error_and_close(c, arm, rp::kTimeout, "no HELLO within --handshake-timeout");
  } else if (c.fd >= 0 && c.hello) {
    if (++c.idle_periods > c.watchdog_periods && (arm.flags & rp::kMoving)) {
      arm.stop();
      arm.flags |= rp::kWatchdog;
    }
    if (now - c.last_message > o.timeout) {
      error_and_close(c, arm, rp::kTimeout, "no complete message for longer than --timeout");
    } else if (o.socket_path.empty() && unread_bytes(c) > o.max_unread_bytes()) {
      // (TCP only: a UNIX socket's queue counts each message's buffer
      // overhead, hundreds of bytes; there a full buffer is the test.)
      close_client(c, arm, "the client does not read its STATEs");
    } else if (now - c.last_state >= o.lag) {
      c.last_state = now;
      if (!send(c, rp::MsgType::State, arm, o)) close_client(c, arm, "send failed (the client does not read)");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);

  Arm arm = initial_arm(o);
  const int lfd = o.socket_path.empty() ? listen_tcp(o) : listen_unix(o);
  if (lfd < 0) return 1;

  Client c;
  bool served = false;
  double next_tick = now_s() + o.period, last_step = now_s();
  while (!g_quit) {
    // Wait for input until the next tick.
    pollfd fds[2] = {{lfd, POLLIN, 0}, {c.fd, POLLIN, 0}};
    const double wait = std::max(0.0, next_tick - now_s());
    timespec ts{static_cast<time_t>(wait), static_cast<long>((wait - std::floor(wait)) * 1e9)};
    const int ready = ppoll(fds, c.fd >= 0 ? 2 : 1, &ts, nullptr);
    if (ready < 0 && errno != EINTR) break;
    // The current client first: one that has just hung up frees the slot
    // before a connection that arrived in the same wake-up is judged.
    if (c.fd >= 0 && ready > 0 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR)))
      if (!read_client(c, arm, o) && o.once) break;
    if (ready > 0 && (fds[0].revents & POLLIN) && accept_client(lfd, c, o)) served = true;
    const double now = now_s();
    if (now < next_tick) continue;
    // One tick: integrate, watchdog, report.
    next_tick += o.period;
    if (next_tick < now) next_tick = now + o.period;  // fell behind: do not burst
    // The time that really passed (a late tick on a loaded machine moves
    // the arm as far as the real one would), at most 25 periods at once.
    arm.step(o, std::min(now - last_step, 25 * o.period));
    last_step = now;
    play_adversary(o, c, now);
    tick_client(c, arm, o, now);
    if (o.once && served && c.fd < 0) break;
  }
  if (c.fd >= 0) close_client(c, arm, "server exiting");
  ::close(lfd);
  if (!o.socket_path.empty()) ::unlink(o.socket_path.c_str());
  return 0;
}
