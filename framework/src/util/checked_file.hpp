// Writing a run's output files so that a failure is never silent: a full
// disk, a read-only directory or a path that is a directory gave exit 0 and
// "converged" with a cut log.csv and an empty summary.json.
#pragma once

#include "softservo/error.hpp"

#include <string>

namespace softservo::host {

// An output of the run could not be written completely ("cannot write
// PATH: reason"). `softservo run` ends with exit 1 and that one line.
class OutputError : public Error {
 public:
  using Error::Error;
};

// Replaces `path` with `text`: every write and the close are checked.
// Throws OutputError naming the path and the system's reason.
void write_whole_file(const std::string& path, const std::string& text);

}  // namespace softservo::host
