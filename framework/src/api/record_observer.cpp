#include "api/record_observer.hpp"

#include <algorithm>

namespace softservo::host {

namespace {
// A reservation of at most this many values (256 MiB): a run planned to
// last longer grows its record as it goes.
constexpr std::size_t kMaxReservedValues = std::size_t{32} << 20;

const char* group_name(LogGroup g) { return log_group(g).prefix; }
}  // namespace

RecordObserver::RecordObserver(long planned_rows) : planned_rows_(std::max(1L, planned_rows)) {}

void RecordObserver::on_start(const View& v) {
  schema_.emplace(v.pipeline, v.s.size());
  const std::size_t columns = schema_->columns().names().size();
  values_.reserve(std::min(kMaxReservedValues, static_cast<std::size_t>(planned_rows_) * columns));
}

void RecordObserver::on_cycle(const View& v) {
  if (schema_) schema_->write_row(v.signals, *this);
}

softservo::Record RecordObserver::take(const LogUnits& units) {
  softservo::Record r;
  if (!schema_) return r;
  for (auto& c : schema_->columns().columns(units))
    r.columns.push_back({std::move(c.name), c.group == LogGroup::extra ? "extra" : group_name(c.group), c.i, c.j,
                         std::move(c.unit), std::move(c.meaning)});
  r.values = std::move(values_);
  return r;
}

}  // namespace softservo::host
