// The columns of log.csv, defined once: each field has its header names and
// the accessor that writes its values, so the header and every row come from
// the same list and cannot drift apart.
#pragma once

#include "run/csv_log.hpp"
#include "run/cycle_signals.hpp"
#include "run/pipeline.hpp"

#include <functional>
#include <string>
#include <vector>

namespace softservo::host {

struct LogField {
  std::vector<std::string> columns;  // header names; the field writes exactly this many values
  std::function<void(const CycleSignals&, CsvLog&)> write;
};

class LogSchema {
 public:
  // The host's columns (t, phase, x0.., s0.., valid0.., eta0.., err0.., u0..,
  // p0.., H, A00.. row-major, z0.., etadot0.., xdot0.., cond, near_singular,
  // limited), then the extra columns each component asks for, named
  // "<table>.<name>" (world, camera, tracker, estimator, controller, robots[i]).
  LogSchema(const Pipeline& p, int k);

  std::vector<std::string> header() const;
  // [loop] One row: every field's values, then the end of the line.
  void write_row(const CycleSignals& sig, CsvLog& log) const;

 private:
  void add(std::vector<std::string> columns, std::function<void(const CycleSignals&, CsvLog&)> write);
  void add_component(const Component* c, const std::string& table);

  std::vector<LogField> fields_;
};

}  // namespace softservo::host
