// softservo/robot_protocol.hpp — the softservo robot protocol
// (docs/robot-protocol.md), version 1: framing, message types and the few
// socket helpers the `tcp_velocity` driver, the `softservo-robot-server`
// reference server (the fake peer of `conformance --peer`) and an
// out-of-tree driver or bridge share. Header-only, POSIX; it depends on
// nothing else of the SDK.
//
// Every message is a 16-byte header followed by `count` IEEE-754 binary64
// values, all little-endian:
//
//   offset 0  u32 magic  'S','R','P','1'
//          4  u16 type   (MsgType)
//          6  u16 count  number of f64 that follow (<= kMaxValues)
//          8  u32 seq    sender's sequence number, +1 per message, from 1
//         12  u32 ack    STATE/STOPPED: seq of the last VELOCITY applied;
//                        client messages: seq of the last STATE received
#pragma once

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <poll.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <unistd.h>

namespace softservo::robot_protocol {

constexpr std::uint32_t kMagic = 0x31505253u;  // "SRP1" in memory order
constexpr std::size_t kHeaderBytes = 16;
constexpr std::uint16_t kMaxValues = 64;
constexpr std::uint16_t kDefaultPort = 30100;

enum class MsgType : std::uint16_t {
  Hello = 1,      // client → server: [period_s, watchdog_periods, dof]
  Welcome = 2,    // server → client: [dof, max_velocity, max_acceleration, x_0 .. x_{dof-1}]
  Velocity = 3,   // client → server: [u_0 .. u_{dof-1}], units/s, held until the next one
  State = 4,      // server → client, every server period: [x_0 .. x_{dof-1}, flags]
  Stop = 5,       // client → server: []  velocity to zero now
  Stopped = 6,    // server → client: [x_0 .. x_{dof-1}, flags]  confirms zero velocity
  Heartbeat = 7,  // client → server: []  "still here" while no velocity is sent
  Error = 8,      // server → client: [code]  then the server closes the connection
};

// STATE / STOPPED flags (bit set, as a double holding an integer).
enum Flags : std::uint32_t {
  kMoving = 1u << 0,    // commanded velocity is not zero
  kWatchdog = 1u << 1,  // stopped by the watchdog (no VELOCITY for watchdog_periods)
  kRefused = 1u << 2,   // the last VELOCITY was refused (non-finite, over max_velocity, wrong size)
  kAtLimit = 1u << 3,   // an axis sits at the server's workspace limit
};

// ERROR codes. kBadHello covers every message out of protocol: one before
// HELLO, a second HELLO, a HELLO with unsafe values, a server-only type, a
// STOP or HEARTBEAT that carries values.
enum ErrorCode : std::uint32_t { kBadMagic = 1, kBadHello = 2, kBadDof = 3, kTooLong = 4, kTimeout = 5 };

// What a HELLO may ask for. A watchdog longer than kMaxWatchdogPeriods would
// in effect switch it off; a period outside (0, 1] s is not a control loop.
constexpr double kMaxHelloPeriod = 1.0;
constexpr int kMaxWatchdogPeriods = 1000;
constexpr int kMaxDof = 32;

struct Header {
  std::uint32_t magic = kMagic;
  std::uint16_t type = 0;
  std::uint16_t count = 0;
  std::uint32_t seq = 0;
  std::uint32_t ack = 0;
};

struct Message {
  Header h;
  std::array<double, kMaxValues> v{};
  MsgType type() const { return static_cast<MsgType>(h.type); }
};

// x86-64 and AArch64 Linux are little-endian; the static_assert keeps an
// unexpected port from silently speaking another byte order.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the robot protocol is little-endian");

// Encodes into `out` (kHeaderBytes + 8·count bytes); returns that size.
inline std::size_t encode(const Message& m, unsigned char* out) {
  std::memcpy(out + 0, &m.h.magic, 4);
  std::memcpy(out + 4, &m.h.type, 2);
  std::memcpy(out + 6, &m.h.count, 2);
  std::memcpy(out + 8, &m.h.seq, 4);
  std::memcpy(out + 12, &m.h.ack, 4);
  std::memcpy(out + kHeaderBytes, m.v.data(), 8u * m.h.count);
  return kHeaderBytes + 8u * m.h.count;
}

constexpr std::size_t kMaxMessageBytes = kHeaderBytes + 8u * kMaxValues;

// Accumulates received bytes and cuts them into messages. Fixed-size: no
// allocation.
class Decoder {
 public:
  // Bad: the magic is wrong. TooLong: count > kMaxValues (ERROR 4). Both
  // mean the stream is corrupt; the buffer is left as it is.
  enum class Result { Message, NeedMore, Bad, TooLong };

  // Room for the next recv().
  unsigned char* space() { return buf_.data() + used_; }
  std::size_t space_left() const { return buf_.size() - used_; }
  void received(std::size_t n) { used_ += n; }

  // Takes the next complete message out of the buffer.
  Result next(Message& m) {
    if (used_ < kHeaderBytes) return Result::NeedMore;
    std::memcpy(&m.h.magic, buf_.data() + 0, 4);
    std::memcpy(&m.h.type, buf_.data() + 4, 2);
    std::memcpy(&m.h.count, buf_.data() + 6, 2);
    std::memcpy(&m.h.seq, buf_.data() + 8, 4);
    std::memcpy(&m.h.ack, buf_.data() + 12, 4);
    if (m.h.magic != kMagic) return Result::Bad;
    if (m.h.count > kMaxValues) return Result::TooLong;
    const std::size_t size = kHeaderBytes + 8u * m.h.count;
    if (used_ < size) return Result::NeedMore;
    std::memcpy(m.v.data(), buf_.data() + kHeaderBytes, 8u * m.h.count);
    std::memmove(buf_.data(), buf_.data() + size, used_ - size);
    used_ -= size;
    return Result::Message;
  }

 private:
  std::array<unsigned char, 8 * kMaxMessageBytes> buf_{};
  std::size_t used_ = 0;
};

// ---- checks of message contents, shared by both sides (and fuzzed) ----

// True when v is a whole number in [lo, hi] (no NaN, no 2.7 taken as 2).
inline bool is_integer_in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi && std::floor(v) == v;
}

// The server's check of a HELLO for a `dof`-coordinate arm: 0 when it is
// acceptable, else the ERROR code to answer (kBadDof for another dof, kBadHello
// for anything else: wrong count, a period outside (0, 1] s, a watchdog not a
// whole number of periods in [1, kMaxWatchdogPeriods], a dof not an integer).
inline std::uint32_t check_hello(const Message& m, int dof) {
  if (m.h.count != 3) return kBadHello;
  const double period = m.v[0], watchdog = m.v[1], d = m.v[2];
  if (!(std::isfinite(period) && period > 0 && period <= kMaxHelloPeriod)) return kBadHello;
  if (!is_integer_in(watchdog, 1, kMaxWatchdogPeriods)) return kBadHello;
  if (!is_integer_in(d, 1, kMaxDof)) return kBadHello;
  if (static_cast<int>(d) != dof) return kBadDof;
  return 0;
}

// The client's check of a WELCOME: nullptr when it is acceptable for a
// `dof`-coordinate robot, else the reason. Limits must be > 0 (inf = none),
// the coordinates finite.
inline const char* check_welcome(const Message& m, int dof) {
  if (m.type() != MsgType::Welcome) return "expected WELCOME from the server";
  if (m.h.count != 3 + dof) return "WELCOME has the wrong number of values";
  if (!is_integer_in(m.v[0], 1, kMaxDof) || static_cast<int>(m.v[0]) != dof) return "the server has another dof";
  if (!(m.v[1] > 0) || !(m.v[2] > 0)) return "WELCOME carries a limit that is not > 0";
  for (int i = 0; i < dof; ++i)
    if (!std::isfinite(m.v[3 + static_cast<std::size_t>(i)])) return "WELCOME carries a non-finite coordinate";
  return nullptr;
}

// The client's check of a STATE or STOPPED: nullptr when it carries exactly
// `dof` finite coordinates and a flags value that is a whole number in
// [0, 2^32); then `flags` is set. Else the reason (a STATE without values
// would keep the link alive while x never updates).
inline const char* check_state(const Message& m, int dof, std::uint32_t& flags) {
  if (m.h.count != dof + 1) return "STATE with the wrong number of values";
  for (int i = 0; i < dof; ++i)
    if (!std::isfinite(m.v[static_cast<std::size_t>(i)])) return "STATE with a non-finite coordinate";
  const double f = m.v[static_cast<std::size_t>(dof)];
  if (!is_integer_in(f, 0, 4294967295.0)) return "STATE with malformed flags";
  flags = static_cast<std::uint32_t>(f);
  return nullptr;
}

// Sends a whole message without blocking for long: a socket whose send
// buffer stays full for `timeout_ms` is treated as a dead link. Returns false
// on any failure (errno set). MSG_NOSIGNAL: a closed peer is an error, not a
// SIGPIPE that kills the host.
inline bool send_message(int fd, const Message& m, int timeout_ms = 100) {
  unsigned char buf[kMaxMessageBytes];
  const std::size_t n = encode(m, buf);
  std::size_t sent = 0;
  while (sent < n) {
    const ssize_t k = ::send(fd, buf + sent, n - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (k > 0) {
      sent += static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) {
        errno = ETIMEDOUT;
        return false;
      }
      continue;
    }
    return false;
  }
  return true;
}

// Reads what is available (never blocks). Returns the bytes read, 0 when
// the peer closed the connection, -1 on an error other than "nothing yet"
// (then errno is set), or -2 when nothing was available.
inline ssize_t receive_available(int fd, Decoder& d) {
  const ssize_t k = ::recv(fd, d.space(), d.space_left(), MSG_DONTWAIT);
  if (k > 0) d.received(static_cast<std::size_t>(k));
  if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return -2;
  return k;
}

}  // namespace softservo::robot_protocol
