#include "util/checked_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace softservo::host {

namespace {

[[noreturn]] void fail(const std::string& path, int e) {
  throw OutputError("cannot write " + path + ": " + std::strerror(e));
}

// Every byte of `text` to `fd`; the errno of the failure, or 0.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t k = ::write(fd, text.data() + done, text.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return k < 0 ? errno : EIO;
    done += static_cast<std::size_t>(k);
  }
  return 0;
}

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string mib(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

namespace {

// Writes `text` to `file`; a failure is reported under `named` (the file
// the caller means, when `file` is its temporary).
void write_as(const std::string& file, const std::string& named, const std::string& text) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(named, errno);
  if (const int e = write_all(fd, text); e != 0) {
    ::close(fd);
    fail(named, e);
  }
  // close() reports what a deferred write could not do (NFS, quotas).
  if (::close(fd) != 0) fail(named, errno);
}

}  // namespace

void write_whole_file(const std::string& path, const std::string& text) { write_as(path, path, text); }

void replace_file_atomically(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  try {
    write_as(partial, path, text);
  } catch (const OutputError&) {
    ::unlink(partial.c_str());
    throw;
  }
  if (::rename(partial.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(partial.c_str());
    fail(path, e);
  }
}

ReadResult try_read_regular_file(const std::string& path, std::size_t cap, const std::string& what) {
  ReadResult r;
  const auto refuse = [&](const std::string& why) {
    r.reason = why;
    return r;
  };
  // O_NONBLOCK for the open only: a FIFO's open would wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) return refuse(std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return refuse(std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return refuse("it is " + kind_of(st.st_mode) + ", not " + what);
  }
  if (static_cast<std::uint64_t>(st.st_size) > cap) {
    ::close(fd);
    return refuse(std::to_string(st.st_size) + " bytes, more than the " + mib(cap) + " " + what + " may have");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  // Read to the cap, not to st_size: the file may grow while it is read.
  r.text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  char chunk[65536];
  while (true) {
    const ssize_t k = ::read(fd, chunk, sizeof chunk);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      const int e = errno;
      ::close(fd);
      r.text.clear();
      return refuse(std::strerror(e));
    }
    if (k == 0) break;
    if (got + static_cast<std::size_t>(k) > cap) {
      ::close(fd);
      r.text.clear();
      return refuse("it grew past the " + mib(cap) + " " + what + " may have while it was read");
    }
    if (got + static_cast<std::size_t>(k) > r.text.size()) r.text.resize(got + static_cast<std::size_t>(k));
    std::memcpy(r.text.data() + got, chunk, static_cast<std::size_t>(k));
    got += static_cast<std::size_t>(k);
  }
  ::close(fd);
  r.text.resize(got);
  return r;
}

std::string read_regular_file(const std::string& path, std::size_t cap, const std::string& what) {
  ReadResult r = try_read_regular_file(path, cap, what);
  if (!r.reason.empty()) throw Error("cannot read " + path + ": " + r.reason);
  return std::move(r.text);
}

}  // namespace softservo::host
