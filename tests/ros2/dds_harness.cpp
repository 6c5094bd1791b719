#include "dds_harness.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace softservo::ros2test {

namespace {

// Whether a UDP port on 127.0.0.1 is free now.
bool udp_free(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// RTPS's port mapping (DDS-RTPS 9.6.1.1): participant i of domain d takes
// its discovery unicast port 7400 + 250 d + 10 + 2 i. A domain whose first
// two participants' ports are free has nobody in it on this machine.
bool domain_free(std::uint32_t d) {
  const int base = 7400 + 250 * static_cast<int>(d) + 10;
  return udp_free(base) && udp_free(base + 2);
}

}  // namespace

TestDomain::TestDomain() {
  // Start where this process's id says, so test programs started together
  // rarely probe the same domains; 100..229 stays clear of the usual 0..99.
  const std::uint32_t start = 100 + static_cast<std::uint32_t>(::getpid()) % 130;
  id_ = start;
  for (std::uint32_t k = 0; k < 130; ++k) {
    const std::uint32_t d = 100 + (start - 100 + k) % 130;
    if (domain_free(d)) {
      id_ = d;
      break;
    }
  }
  ::setenv("ROS_DOMAIN_ID", std::to_string(id_).c_str(), 1);
  ::setenv("CYCLONEDDS_URI",
           "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
           "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
           "</Discovery></Domain></CycloneDDS>",
           1);
  ::unsetenv("ROS_LOCALHOST_ONLY");
  std::string tmpl = (std::filesystem::temp_directory_path() / "softservo-ros2-XXXXXX").string();
  dir_ = ::mkdtemp(tmpl.data()) ? tmpl : std::filesystem::temp_directory_path().string();
}

TestDomain::~TestDomain() {
  std::error_code ec;
  if (dir_.find("softservo-ros2-") != std::string::npos) std::filesystem::remove_all(dir_, ec);
}

TestDomain& domain() {
  static TestDomain d;
  return d;
}

}  // namespace softservo::ros2test
