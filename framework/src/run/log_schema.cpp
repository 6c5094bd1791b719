#include "run/log_schema.hpp"

#include <memory>

namespace softservo::host {

namespace {

using S = const CycleSignals&;
// The values of one host group, in the order of its names.
LogField writer_of(LogGroup g) {
  switch (g) {
    case LogGroup::t:
      return [](S s, LogRow& l) { l.push(s.t); };
    case LogGroup::phase:
      return [](S s, LogRow& l) { l.push(static_cast<double>(s.phase)); };
    case LogGroup::x:
      return [](S s, LogRow& l) { l.push(s.x); };
    case LogGroup::s:
      return [](S s, LogRow& l) { l.push(s.s.uv); };
    case LogGroup::valid:
      return [](S s, LogRow& l) {
        for (auto v : s.s.valid) l.push(v ? 1.0 : 0.0);
      };
    case LogGroup::eta:
      return [](S s, LogRow& l) { l.push(s.eta); };
    case LogGroup::err:
      return [](S s, LogRow& l) { l.push(s.err); };
    case LogGroup::u:
      return [](S s, LogRow& l) { l.push(s.u_sent); };
    case LogGroup::p:
      return [](S s, LogRow& l) { l.push(s.out.p); };
    case LogGroup::H:
      return [](S s, LogRow& l) { l.push(s.out.energy); };
    case LogGroup::A:
      return [](S s, LogRow& l) {  // row-major, as LogColumns names them
        for (Eigen::Index i = 0; i < s.A.rows(); ++i)
          for (Eigen::Index j = 0; j < s.A.cols(); ++j) l.push(s.A(i, j));
      };
    case LogGroup::z:
      return [](S s, LogRow& l) { l.push(s.z); };
    case LogGroup::etadot:
      return [](S s, LogRow& l) { l.push(s.etadot); };
    case LogGroup::xdot:
      return [](S s, LogRow& l) { l.push(s.xdot); };
    case LogGroup::cond:
      return [](S s, LogRow& l) { l.push(s.condition); };
    case LogGroup::near_singular:
      return [](S s, LogRow& l) { l.push(s.out.near_singular ? 1.0 : 0.0); };
    case LogGroup::limited:
      return [](S s, LogRow& l) { l.push(s.limited ? 1.0 : 0.0); };
    case LogGroup::degenerate:
      return [](S s, LogRow& l) { l.push(s.degenerate >= 0 ? 1.0 : 0.0); };
    case LogGroup::progress:
      return [](S s, LogRow& l) { l.push(static_cast<double>(s.progress)); };
    case LogGroup::dither:
      return [](S s, LogRow& l) { l.push(s.dither); };
    case LogGroup::extra:
      break;  // the components' own, added by add_component
  }
  return {};
}

}  // namespace

LogSchema::LogSchema(const Pipeline& p, int k) {
  std::vector<std::string> extras;
  // Every component's own columns, named after its table, in the kinds
  // table's order.
  for (const auto& c : p.components()) add_component(c.component, c.table, extras);
  // The components' fields were added first (to learn their names); the
  // host's come before them in the file.
  std::vector<LogField> component_fields = std::move(fields_);
  fields_.clear();
  columns_ = LogColumns(LogShape{p.m, p.n, k, std::move(extras)});
  for (const auto& info : log_groups())
    if (info.group != LogGroup::extra) fields_.push_back(writer_of(info.group));
  fields_.insert(fields_.end(), component_fields.begin(), component_fields.end());
}

// A component's own columns: asked once for their names, then each row for
// their values, through a buffer of that size (no allocation per row).
void LogSchema::add_component(const Component* c, const std::string& table, std::vector<std::string>& extras) {
  if (!c) return;
  const auto names = c->log_columns();
  if (names.empty()) return;
  for (const auto& n : names) extras.push_back(table + "." + n);
  auto buffer = std::make_shared<Vector>(Vector::Zero(static_cast<Eigen::Index>(names.size())));
  fields_.emplace_back([c, buffer](S, LogRow& l) {
    c->log_values(*buffer);
    l.push(*buffer);
  });
}

void LogSchema::write_row(const CycleSignals& sig, LogRow& log) const {
  for (const auto& write : fields_) write(sig, log);
  log.end_row();
}

}  // namespace softservo::host
