// A run's per-cycle record kept in memory: the same columns as log.csv, from
// the same schema (run/log_schema.hpp), at full double precision. It is one
// of the loop's observers, so the loop itself does not know it exists.
#pragma once

#include "run/log_row.hpp"
#include "run/log_schema.hpp"
#include "run/loop.hpp"
#include "softservo/host.hpp"

#include <memory>
#include <optional>

namespace softservo::host {

class RecordObserver final : public CycleObserver, private LogRow {
 public:
  // Rows reserved up front, so that a run of up to that many cycles does
  // not allocate while it goes on (longer runs grow the record).
  explicit RecordObserver(long planned_rows);

  bool needs_frame() const override { return false; }
  void on_start(const View& v) override;
  void on_cycle(const View& v) override;

  // The record, its columns with the units of the run; moves it out.
  softservo::Record take(const LogUnits& units);

 private:
  void push(double v) override { values_.push_back(v); }
  void end_row() override {}

  long planned_rows_;
  std::optional<LogSchema> schema_;
  std::vector<double> values_;
};

}  // namespace softservo::host
