#include "run/log_columns.hpp"

#include "softservo/error.hpp"

#include <algorithm>
#include <unordered_set>

namespace softservo::host {

const std::vector<LogGroupInfo>& log_groups() {
  // The order is the file's (a contract up to `limited`; new groups go after it).
  static const std::vector<LogGroupInfo> groups{
      {LogGroup::t, "t", LogSize::one, LogUnit::seconds, "loop time"},
      {LogGroup::phase, "phase", LogSize::one, LogUnit::none, "0 initialisation, 1 control, 2 hold"},
      {LogGroup::x, "x", LogSize::n, LogUnit::x, "robot coordinate"},
      {LogGroup::s, "s", LogSize::two_k, LogUnit::pixels, "tracked point, u/v pairs"},
      {LogGroup::valid, "valid", LogSize::k, LogUnit::none, "1 if the point was valid"},
      {LogGroup::eta, "eta", LogSize::m, LogUnit::eta, "feature coordinate η"},
      {LogGroup::err, "err", LogSize::m, LogUnit::eta, "error Δη = η − η*"},
      {LogGroup::u, "u", LogSize::n, LogUnit::x_rate, "the command actually sent (0 when nothing was sent)"},
      {LogGroup::p, "p", LogSize::m, LogUnit::eta_rate, "the law's state p (eq. 11)"},
      {LogGroup::H, "H", LogSize::one, LogUnit::mixed, "the law's energy H (eq. 13)"},
      {LogGroup::A, "A", LogSize::m_by_n, LogUnit::eta_per_x, "estimated Jacobian Â, row-major"},
      {LogGroup::z, "z", LogSize::m, LogUnit::eta_rate, "estimated flow Â·ẋ (eq. 31)"},
      {LogGroup::etadot, "etadot", LogSize::m, LogUnit::eta_rate, "measured flow η̇"},
      {LogGroup::xdot, "xdot", LogSize::n, LogUnit::x_rate, "measured robot velocity ẋ"},
      {LogGroup::cond, "cond", LogSize::one, LogUnit::none, "condition number of Â"},
      {LogGroup::near_singular, "near_singular", LogSize::one, LogUnit::none, "the law's near-singular flag"},
      {LogGroup::limited, "limited", LogSize::one, LogUnit::none, "1 when the guard limited u"},
      {LogGroup::degenerate, "degenerate", LogSize::one, LogUnit::none,
       "1 when a feature flagged its input degenerate (the robots are held)"},
      {LogGroup::progress, "progress", LogSize::one, LogUnit::none,
       "the progress monitor's action: 0 none, 1 relearn, 2 lower gain, 3 both, 4 fault"},
      {LogGroup::dither, "dither", LogSize::one, LogUnit::x_rate,
       "‖d‖ of the dither added to the law's command under noise (0 = none)"},
      {LogGroup::extra, "", LogSize::extras, LogUnit::declared, "a column a component asks for (<owner>.<name>)"},
  };
  return groups;
}

const LogGroupInfo& log_group(LogGroup g) {
  // The table is in the enumeration's order, one row each (log_columns_test).
  return log_groups()[static_cast<std::size_t>(g)];
}

LogColumns::LogColumns(LogShape shape) : shape_(std::move(shape)) {}

int LogColumns::size(LogGroup g) const {
  switch (log_group(g).size) {
    case LogSize::one:
      return 1;
    case LogSize::m:
      return shape_.m;
    case LogSize::n:
      return shape_.n;
    case LogSize::k:
      return shape_.k;
    case LogSize::two_k:
      return 2 * shape_.k;
    case LogSize::m_by_n:
      return shape_.m * shape_.n;
    case LogSize::extras:
      return static_cast<int>(shape_.extras.size());
  }
  return 0;
}

std::string LogColumns::name(LogGroup g, int i, int j) const {
  const LogGroupInfo& info = log_group(g);
  const auto out_of_range = [&] {
    return Error(std::string("log column ") + (info.prefix[0] ? info.prefix : "extra") + " [" + std::to_string(i) +
                 (info.size == LogSize::m_by_n ? "," + std::to_string(j) : std::string()) + "] is outside the log's " +
                 std::to_string(size(g)) + " entries");
  };
  switch (info.size) {
    case LogSize::one:
      return info.prefix;
    case LogSize::extras:
      if (i < 0 || i >= size(g)) throw out_of_range();
      return shape_.extras[static_cast<std::size_t>(i)];
    case LogSize::m_by_n:
      if (i < 0 || i >= shape_.m || j < 0 || j >= shape_.n) throw out_of_range();
      // Row and column run together while each is one digit, as they always
      // have; with a two-digit index they are kept apart.
      return info.prefix + std::to_string(i) + (shape_.m > 10 || shape_.n > 10 ? "_" : "") + std::to_string(j);
    default:
      if (i < 0 || i >= size(g)) throw out_of_range();
      return info.prefix + std::to_string(i);
  }
}

std::vector<std::string> LogColumns::names(LogGroup g) const {
  std::vector<std::string> out;
  if (log_group(g).size == LogSize::m_by_n) {
    for (int i = 0; i < shape_.m; ++i)
      for (int j = 0; j < shape_.n; ++j) out.push_back(name(g, i, j));
    return out;
  }
  for (int i = 0, n = size(g); i < n; ++i) out.push_back(name(g, i));
  return out;
}

std::vector<std::string> LogColumns::names() const {
  std::vector<std::string> out;
  for (const auto& info : log_groups()) {
    auto group = names(info.group);
    out.insert(out.end(), group.begin(), group.end());
  }
  return out;
}

namespace {

std::optional<std::string> at(const std::vector<std::string>& units, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= units.size()) return std::nullopt;
  return units[static_cast<std::size_t>(i)];
}

std::optional<std::string> per_second(const std::optional<std::string>& u) {
  if (!u) return std::nullopt;
  return u->empty() ? "1/s" : *u + "/s";
}

std::optional<std::string> ratio(const std::optional<std::string>& a, const std::optional<std::string>& b) {
  if (!a || !b) return std::nullopt;
  if (b->empty()) return a;
  return (a->empty() ? std::string("1") : *a) + "/" + *b;
}

std::optional<std::string> unit_of(LogUnit rule, const LogUnits& units, int i, int j) {
  switch (rule) {
    case LogUnit::seconds:
      return "s";
    case LogUnit::pixels:
      return "px";
    case LogUnit::none:
      return "";
    case LogUnit::eta:
      return at(units.eta, i);
    case LogUnit::eta_rate:
      return per_second(at(units.eta, i));
    case LogUnit::x:
      return at(units.x, i);
    case LogUnit::x_rate:
      return per_second(at(units.x, i));
    case LogUnit::eta_per_x:
      return ratio(at(units.eta, i), at(units.x, j));
    case LogUnit::mixed:
    case LogUnit::declared:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

std::vector<LogColumn> LogColumns::columns(const LogUnits& units) const {
  std::vector<LogColumn> out;
  for (const auto& info : log_groups()) {
    const auto add = [&](int i, int j) {
      out.push_back(LogColumn{name(info.group, std::max(i, 0), std::max(j, 0)), info.group, i, j,
                              unit_of(info.unit, units, i, j), info.meaning});
    };
    switch (info.size) {
      case LogSize::one:
        add(-1, -1);
        break;
      case LogSize::m_by_n:
        for (int i = 0; i < shape_.m; ++i)
          for (int j = 0; j < shape_.n; ++j) add(i, j);
        break;
      default:
        for (int i = 0, n = size(info.group); i < n; ++i) add(i, -1);
    }
  }
  return out;
}

LogColumns LogColumns::of_header(const std::vector<std::string>& header) {
  const std::unordered_set<std::string> present(header.begin(), header.end());
  const auto count = [&](LogGroup g) {
    int n = 0;
    while (present.count(log_group(g).prefix + std::to_string(n))) ++n;
    return n;
  };
  LogShape shape;
  shape.m = std::max(count(LogGroup::eta), count(LogGroup::err));
  shape.n = count(LogGroup::x);
  shape.k = std::max(count(LogGroup::valid), count(LogGroup::s) / 2);
  const LogColumns host(shape);
  const auto own = host.names();
  const std::unordered_set<std::string> host_names(own.begin(), own.end());
  for (const auto& c : header)
    if (!host_names.count(c)) shape.extras.push_back(c);
  return LogColumns(std::move(shape));
}

std::vector<LogColumn> log_columns(const LogShape& shape, const LogUnits& units) {
  return LogColumns(shape).columns(units);
}

}  // namespace softservo::host
