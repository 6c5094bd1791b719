#include "util/checked_file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

namespace softservo::host {

namespace {
[[noreturn]] void fail(const std::string& path, int e) {
  throw OutputError("cannot write " + path + ": " + std::strerror(e));
}
}  // namespace

void write_whole_file(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, errno);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t k = ::write(fd, text.data() + done, text.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      const int e = k < 0 ? errno : EIO;
      ::close(fd);
      fail(path, e);
    }
    done += static_cast<std::size_t>(k);
  }
  // close() reports what a deferred write could not do (NFS, quotas).
  if (::close(fd) != 0) fail(path, errno);
}

}  // namespace softservo::host
