// libFuzzer target: the robot protocol decoder and the message checks both
// sides run on what they receive (sdk/include/softservo/robot_protocol.hpp).
//
// The input is a byte stream as it could arrive on the socket. Its first
// byte picks how the stream is cut into recv() chunks, so a message split at
// any byte is decoded too. Every decoded message goes through check_hello,
// check_welcome and check_state for 1..3 DOF. Asserted: no memory error or
// undefined behaviour (the sanitizers), count <= 64 for every message, the
// buffer never overruns, a corrupt stream stays corrupt, and a message a
// check accepts really holds the promised values (finite, integral flags).
#include <softservo/robot_protocol.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace rp = softservo::robot_protocol;

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

void check_message(const rp::Message& m) {
  require(m.h.magic == rp::kMagic);
  require(m.h.count <= rp::kMaxValues);
  for (int dof = 1; dof <= 3; ++dof) {
    const std::uint32_t hello = rp::check_hello(m, dof);
    require(hello == 0 || hello == rp::kBadHello || hello == rp::kBadDof);
    if (hello == 0) {
      require(m.h.count == 3);
      require(m.v[0] > 0 && m.v[0] <= rp::kMaxHelloPeriod);
      require(m.v[1] >= 1 && m.v[1] <= rp::kMaxWatchdogPeriods && std::floor(m.v[1]) == m.v[1]);
      require(m.v[2] == dof);
    }
    if (rp::check_welcome(m, dof) == nullptr) {
      require(m.h.count == 3 + dof && m.v[0] == dof && m.v[1] > 0 && m.v[2] > 0);
      for (int i = 0; i < dof; ++i) require(std::isfinite(m.v[3 + static_cast<std::size_t>(i)]));
    }
    std::uint32_t flags = 0xdeadbeef;
    if (rp::check_state(m, dof, flags) == nullptr) {
      require(m.h.count == dof + 1);
      for (int i = 0; i < dof; ++i) require(std::isfinite(m.v[static_cast<std::size_t>(i)]));
      require(static_cast<double>(flags) == m.v[static_cast<std::size_t>(dof)]);
    }
  }
  // Round trip: what was decoded encodes to the same bytes' length.
  unsigned char out[rp::kMaxMessageBytes];
  require(rp::encode(m, out) == rp::kHeaderBytes + 8u * m.h.count);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 97;  // recv() sizes from 1 to 97 bytes
  ++data;
  --size;
  rp::Decoder d;
  rp::Message m;
  std::size_t pos = 0;
  bool corrupt = false;
  while (pos < size && !corrupt) {
    const std::size_t n = std::min({chunk, size - pos, d.space_left()});
    require(n > 0);  // a decoder with no room left and no message to give is a bug
    std::memcpy(d.space(), data + pos, n);
    d.received(n);
    pos += n;
    for (;;) {
      const rp::Decoder::Result r = d.next(m);
      if (r == rp::Decoder::Result::Message) {
        check_message(m);
        continue;
      }
      if (r == rp::Decoder::Result::Bad || r == rp::Decoder::Result::TooLong) {
        corrupt = true;
        // Stays corrupt: the same answer again, nothing consumed.
        require(d.next(m) == r);
      }
      break;
    }
  }
  return 0;
}
