// Reading and writing the files softservo handles whole, so that a failure
// is never silent and no input can hang or exhaust the host.
//
// Writing: a full disk, a file-size limit (`ulimit -f`), a read-only
// directory or a path that is a directory is `cannot write PATH: reason`,
// never a success with a cut or empty file.
//
// Reading: a pipeline file, a study file, a JSON record or the probe cache
// is opened without blocking (a FIFO would block the open forever), must be
// a regular file (a directory, a FIFO or /dev/zero is refused by what it
// is) and is read only up to a documented cap (a 2 GB sparse file or
// /dev/urandom is refused before it is read).
#pragma once

#include "softservo/error.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace softservo::host {

// An output could not be written completely ("cannot write PATH: reason").
// Every command ends with exit 1 and that one line.
class OutputError : public Error {
 public:
  using Error::Error;
};

// Replaces `path` with `text`: every write and the close are checked.
// Throws OutputError naming the path and the system's reason.
void write_whole_file(const std::string& path, const std::string& text);

// As write_whole_file, but the text goes to PATH.partial first and is
// renamed over PATH once complete: a reader (a resumed sweep, a merge)
// finds the earlier file or the new one, never an empty or cut one. On any
// failure PATH.partial is removed and PATH is left as it was.
void replace_file_atomically(const std::string& path, const std::string& text);

// Caps of what is read whole (documented in docs/architecture.md §4 and
// docs/studies.md).
inline constexpr std::size_t kMaxPipelineFileBytes = std::size_t{16} << 20;  // pipeline and study files
inline constexpr std::size_t kMaxRecordFileBytes = std::size_t{16} << 20;    // summary.json, study.json, case.json
inline constexpr std::size_t kMaxProbeCacheBytes = std::size_t{64} << 20;    // the plugin probe cache

// `path` read whole if it is a regular file of at most `cap` bytes; else
// the reason it is not ("it is a FIFO, not a pipeline file": `what` names
// the expected file). Throws nothing.
struct ReadResult {
  std::string text;
  std::string reason;  // "" when text holds the whole file
};
ReadResult try_read_regular_file(const std::string& path, std::size_t cap, const std::string& what);

// The whole of `path`; throws Error "cannot read PATH: REASON" (it is a
// directory, a FIFO, a device, larger than the cap, unreadable).
std::string read_regular_file(const std::string& path, std::size_t cap, const std::string& what);

}  // namespace softservo::host
