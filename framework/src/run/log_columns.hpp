// The columns of log.csv — their names, order, units and meaning — defined
// once: the writer (run/log_schema.hpp) takes its header from here, and every
// reader (report/run_data.hpp and what reads a RunData: metrics, figures,
// benches, tests; a Python binding through log_columns()) asks here for a
// column instead of spelling its name. docs/architecture.md §6 is the
// contract this table implements.
//
// The sizes are kept apart: m task coordinates (η, Δη, p, z, η̇), n robot
// coordinates (x, u, ẋ), Â with m rows and n columns, k tracked points. A
// pipeline today has m = n; nothing here assumes it.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace softservo::host {

// The host's column groups, in file order, then the components' extras.
enum class LogGroup {
  t,              // loop time
  phase,          // 0 initialisation, 1 control, 2 hold
  x,              // robot coordinates (n)
  s,              // tracked points, u/v pairs (2k)
  valid,          // 1 if the point was valid (k)
  eta,            // η (m)
  err,            // Δη = η − η* (m)
  u,              // the command sent (n)
  p,              // the law's state p, eq. (11) (m)
  H,              // the law's energy H, eq. (13)
  A,              // Â, row-major (m × n)
  z,              // estimated flow Â·ẋ, eq. (31) (m)
  etadot,         // measured η̇ (m)
  xdot,           // measured ẋ (n)
  cond,           // condition number of Â
  near_singular,  // the law's near-singular flag
  limited,        // the guard limited u
  degenerate,     // a feature flagged its input degenerate
  progress,       // the progress monitor's action this cycle
  dither,         // ‖d‖ of the dither added to the law's command
  extra,          // "<owner>.<name>": columns a component asks for
};

// The sizes that decide the columns.
struct LogShape {
  int m = 0;                        // task coordinates
  int n = 0;                        // robot coordinates
  int k = 0;                        // tracked points
  std::vector<std::string> extras;  // full names, "<owner>.<name>", in file order
};

// What a run's coordinates are measured in (summary.json's eta_units and
// x_units): "px", "rad", "m", "" dimensionless. Shorter than m or n (or
// empty): the rest are unknown.
struct LogUnits {
  std::vector<std::string> eta, x;
};

// How a group's unit follows from the run's units.
enum class LogUnit {
  seconds,    // "s"
  pixels,     // "px"
  none,       // dimensionless, a code or a flag
  eta,        // η_i's
  eta_rate,   // η_i's per second
  x,          // x_j's
  x_rate,     // x_j's per second
  eta_per_x,  // η_i's per x_j's (Â)
  mixed,      // no single unit (H sums terms of every η coordinate)
  declared,   // the component's own (not declared: unknown)
};

// How many entries a group has.
enum class LogSize { one, m, n, k, two_k, m_by_n, extras };

// One row of the table of docs/architecture.md §6.
struct LogGroupInfo {
  LogGroup group;
  const char* prefix;  // the names: prefix, prefix + i, or prefix + i + j
  LogSize size;
  LogUnit unit;
  const char* meaning;
};

// Every group, in file order.
const std::vector<LogGroupInfo>& log_groups();
const LogGroupInfo& log_group(LogGroup g);

// One column, for a reader that wants to know what it holds.
struct LogColumn {
  std::string name;
  LogGroup group;
  int i = -1, j = -1;               // its entry in the group (Â: row i, column j); -1 where none
  std::optional<std::string> unit;  // "px", "m/s", "px/m", "1/s", "" dimensionless; nullopt: unknown
  std::string meaning;
};

class LogColumns {
 public:
  LogColumns() = default;
  explicit LogColumns(LogShape shape);

  // The columns a header describes: m counted from eta0, eta1, ...; n from
  // x0, ...; k from valid0, ...; the extras every name the host does not
  // write, in file order. For a log of an older version (no `degenerate`,
  // say) the groups it lacks are simply not in the header: readers check
  // with the header, not the shape (RunData::has).
  static LogColumns of_header(const std::vector<std::string>& header);

  const LogShape& shape() const { return shape_; }
  // Entries of group g for this shape (A: m·n; extra: the extras).
  int size(LogGroup g) const;
  // The name of one column: name(LogGroup::err, 2) is "err2",
  // name(LogGroup::A, 1, 0) is "A10" (while m and n are at most 10; beyond,
  // "A1_0": "A" + row + column would name two entries alike, "A111" for
  // both (1, 11) and (11, 1)). i and j must be in range.
  std::string name(LogGroup g, int i = 0, int j = 0) const;
  // A group's names in file order (A row-major).
  std::vector<std::string> names(LogGroup g) const;
  // The whole header: every group in order, then the extras.
  std::vector<std::string> names() const;
  // Every column with its unit and meaning.
  std::vector<LogColumn> columns(const LogUnits& units = {}) const;

 private:
  LogShape shape_;
};

// The binding's entry: the columns of a log of this shape, with units.
std::vector<LogColumn> log_columns(const LogShape& shape, const LogUnits& units = {});

}  // namespace softservo::host
