// log.csv's columns bound to the cycle's signals: the names come from the
// one table of columns (run/log_columns.hpp), each group with the accessor
// that writes its values, so the header and every row come from the same
// list and cannot drift apart.
#pragma once

#include "run/cycle_signals.hpp"
#include "run/log_columns.hpp"
#include "run/log_row.hpp"
#include "run/pipeline.hpp"

#include <functional>
#include <string>
#include <vector>

namespace softservo::host {

// Writes one group's values (exactly as many as it has columns).
using LogField = std::function<void(const CycleSignals&, LogRow&)>;

class LogSchema {
 public:
  // Every host group of log_groups() (t, phase, x0.., ...), then the extra
  // columns each component asks for, named "<table>.<name>" (world, camera,
  // tracker, estimator, controller, robots[i]).
  LogSchema(const Pipeline& p, int k);

  const LogColumns& columns() const { return columns_; }
  std::vector<std::string> header() const { return columns_.names(); }
  // [loop] One row: every field's values, then the end of the line.
  void write_row(const CycleSignals& sig, LogRow& log) const;

 private:
  void add_component(const Component* c, const std::string& table, std::vector<std::string>& extras);

  LogColumns columns_;
  std::vector<LogField> fields_;
};

}  // namespace softservo::host
