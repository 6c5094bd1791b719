#include "config/toml_convert.hpp"

#include <sstream>

namespace softservo::host {

namespace {

std::optional<double> number(const toml::node& n) {
  if (n.is_floating_point()) return n.as_floating_point()->get();
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  return std::nullopt;
}

std::optional<Doubles> numbers(const toml::node& n) {
  const auto* arr = n.as_array();
  if (!arr) return std::nullopt;
  Doubles out;
  for (const auto& e : *arr) {
    auto x = number(e);
    if (!x) return std::nullopt;
    out.push_back(*x);
  }
  return out;
}

const char* toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

}  // namespace

std::optional<Value> node_to_value(const toml::node& n, const ParamSpec& spec) {
  switch (spec.type()) {
    case ParamType::Bool:
      if (n.is_boolean()) return Value(n.as_boolean()->get());
      return std::nullopt;
    case ParamType::Int:
      if (n.is_integer()) return Value(static_cast<std::int64_t>(n.as_integer()->get()));
      return std::nullopt;
    case ParamType::Double:
      if (auto x = number(n)) return Value(*x);
      return std::nullopt;
    case ParamType::String:
      if (n.is_string()) return Value(n.as_string()->get());
      return std::nullopt;
    case ParamType::Doubles:
      if (spec.scalar_ok())
        if (auto x = number(n)) return Value(Doubles{*x});
      if (auto xs = numbers(n)) return Value(*xs);
      return std::nullopt;
    case ParamType::Ints: {
      const auto* arr = n.as_array();
      if (!arr) return std::nullopt;
      Ints out;
      for (const auto& e : *arr) {
        if (!e.is_integer()) return std::nullopt;
        out.push_back(e.as_integer()->get());
      }
      return Value(out);
    }
    case ParamType::Strings: {
      const auto* arr = n.as_array();
      if (!arr) return std::nullopt;
      Strings out;
      for (const auto& e : *arr) {
        if (!e.is_string()) return std::nullopt;
        out.push_back(e.as_string()->get());
      }
      return Value(out);
    }
    case ParamType::Matrix: {
      const auto* arr = n.as_array();
      if (!arr) return std::nullopt;
      Rows rows;
      for (const auto& e : *arr) {
        auto row = numbers(e);
        if (!row) return std::nullopt;
        rows.push_back(*row);
      }
      return Value(rows);
    }
  }
  return std::nullopt;
}

std::string type_error(const ParamSpec& spec, const toml::node& n) {
  std::ostringstream text;
  n.visit([&](auto&& v) { text << v; });
  std::string shown = text.str();
  if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
  std::string expected = to_string(spec.type());
  if (spec.scalar_ok()) expected += " (or one float for all)";
  return "must be of type " + expected + ", got " + shown + " (" + toml_type_name(n) + ")";
}

namespace {

void insert_leaf(toml::table& t, const std::string& key, const Value& v) {
  struct Visitor {
    toml::table& t;
    const std::string& key;
    void operator()(bool b) const { t.insert_or_assign(key, b); }
    void operator()(std::int64_t i) const { t.insert_or_assign(key, i); }
    void operator()(double d) const { t.insert_or_assign(key, d); }
    void operator()(const std::string& s) const { t.insert_or_assign(key, s); }
    void operator()(const Doubles& d) const {
      toml::array a;
      for (double x : d) a.push_back(x);
      t.insert_or_assign(key, std::move(a));
    }
    void operator()(const Ints& d) const {
      toml::array a;
      for (auto x : d) a.push_back(x);
      t.insert_or_assign(key, std::move(a));
    }
    void operator()(const Strings& d) const {
      toml::array a;
      for (auto& x : d) a.push_back(x);
      t.insert_or_assign(key, std::move(a));
    }
    void operator()(const Rows& r) const {
      toml::array a;
      for (auto& row : r) {
        toml::array ra;
        for (double x : row) ra.push_back(x);
        a.push_back(std::move(ra));
      }
      t.insert_or_assign(key, std::move(a));
    }
  };
  std::visit(Visitor{t, key}, v);
}

}  // namespace

void insert_value(toml::table& table, const std::string& dotted, const Value& v) {
  const std::size_t dot = dotted.find('.');
  if (dot == std::string::npos) return insert_leaf(table, dotted, v);
  const std::string head = dotted.substr(0, dot);
  if (!table.contains(head)) table.insert(head, toml::table{});
  if (auto* sub = table.get(head)->as_table()) insert_value(*sub, dotted.substr(dot + 1), v);
}

}  // namespace softservo::host
