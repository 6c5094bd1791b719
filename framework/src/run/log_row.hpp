// Where one log row goes, value by value: log.csv (run/csv_log.hpp), or a
// run's record kept in memory (api/record_observer.hpp). The schema
// (run/log_schema.hpp) writes every row through this, so the file and the
// memory record hold the same columns in the same order.
#pragma once

#include "softservo/types.hpp"

namespace softservo::host {

class LogRow {
 public:
  virtual ~LogRow() = default;
  // [loop] One value of the row being built; then end_row().
  virtual void push(double v) = 0;
  void push(VectorCRef v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) push(v(i));
  }
  virtual void end_row() = 0;
};

}  // namespace softservo::host
