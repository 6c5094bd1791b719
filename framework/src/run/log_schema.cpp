#include "run/log_schema.hpp"

#include <memory>

namespace softservo::host {

namespace {

std::vector<std::string> indexed(const char* prefix, int n) {
  std::vector<std::string> c;
  for (int i = 0; i < n; ++i) c.push_back(prefix + std::to_string(i));
  return c;
}

std::vector<std::string> row_major(const char* prefix, int m) {
  std::vector<std::string> c;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) c.push_back(prefix + std::to_string(i) + std::to_string(j));
  return c;
}

using S = const CycleSignals&;

}  // namespace

void LogSchema::add(std::vector<std::string> columns, std::function<void(const CycleSignals&, CsvLog&)> write) {
  fields_.push_back(LogField{std::move(columns), std::move(write)});
}

LogSchema::LogSchema(const Pipeline& p, int k) {
  const int m = p.m;
  add({"t"}, [](S s, CsvLog& l) { l.push(s.t); });
  add({"phase"}, [](S s, CsvLog& l) { l.push(static_cast<double>(s.phase)); });
  add(indexed("x", m), [](S s, CsvLog& l) { l.push(s.x); });
  add(indexed("s", 2 * k), [](S s, CsvLog& l) { l.push(s.s.uv); });
  add(indexed("valid", k), [](S s, CsvLog& l) {
    for (auto v : s.s.valid) l.push(v ? 1.0 : 0.0);
  });
  add(indexed("eta", m), [](S s, CsvLog& l) { l.push(s.eta); });
  add(indexed("err", m), [](S s, CsvLog& l) { l.push(s.err); });
  add(indexed("u", m), [](S s, CsvLog& l) { l.push(s.u_sent); });
  add(indexed("p", m), [](S s, CsvLog& l) { l.push(s.out.p); });
  add({"H"}, [](S s, CsvLog& l) { l.push(s.out.energy); });
  add(row_major("A", m), [](S s, CsvLog& l) {
    for (Eigen::Index i = 0; i < s.A.rows(); ++i)
      for (Eigen::Index j = 0; j < s.A.cols(); ++j) l.push(s.A(i, j));
  });
  add(indexed("z", m), [](S s, CsvLog& l) { l.push(s.z); });
  add(indexed("etadot", m), [](S s, CsvLog& l) { l.push(s.etadot); });
  add(indexed("xdot", m), [](S s, CsvLog& l) { l.push(s.xdot); });
  add({"cond"}, [](S s, CsvLog& l) { l.push(s.condition); });
  add({"near_singular"}, [](S s, CsvLog& l) { l.push(s.out.near_singular ? 1.0 : 0.0); });
  add({"limited"}, [](S s, CsvLog& l) { l.push(s.limited ? 1.0 : 0.0); });
  add({"degenerate"}, [](S s, CsvLog& l) { l.push(s.degenerate >= 0 ? 1.0 : 0.0); });

  // Every component's own columns, named after its table, in the kinds
  // table's order.
  for (const auto& c : p.components()) add_component(c.component, c.table);
}

// A component's own columns: asked once for their names, then each row for
// their values, through a buffer of that size (no allocation per row).
void LogSchema::add_component(const Component* c, const std::string& table) {
  if (!c) return;
  const auto names = c->log_columns();
  if (names.empty()) return;
  std::vector<std::string> columns;
  for (const auto& n : names) columns.push_back(table + "." + n);
  auto buffer = std::make_shared<Vector>(Vector::Zero(static_cast<Eigen::Index>(names.size())));
  add(std::move(columns), [c, buffer](S, CsvLog& l) {
    c->log_values(*buffer);
    l.push(*buffer);
  });
}

std::vector<std::string> LogSchema::header() const {
  std::vector<std::string> h;
  for (const auto& f : fields_) h.insert(h.end(), f.columns.begin(), f.columns.end());
  return h;
}

void LogSchema::write_row(const CycleSignals& sig, CsvLog& log) const {
  for (const auto& f : fields_) f.write(sig, log);
  log.end_row();
}

}  // namespace softservo::host
