#include "sweep/toml_text.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <sstream>

namespace softservo::host {

namespace {

bool bare_key(std::string_view k) {
  if (k.empty()) return false;
  for (char c : k)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

std::string quoted_string(const std::string& s) {
  std::ostringstream os;
  os << toml::value<std::string>(s);  // toml++ picks a valid literal or basic string
  return os.str();
}

std::string float_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, end);
  // Keep it a TOML float: 2 -> 2.0 (an integer would fail a float parameter's type check).
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string toml_text(const toml::node& n) {
  if (auto* v = n.as_floating_point()) return float_text(v->get());
  if (auto* v = n.as_integer()) return std::to_string(v->get());
  if (auto* v = n.as_boolean()) return v->get() ? "true" : "false";
  if (auto* v = n.as_string()) return quoted_string(v->get());
  if (auto* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + toml_text(*a->get(i));
    return s + "]";
  }
  if (auto* t = n.as_table()) {
    std::string s = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      const std::string key(k.str());
      s += (first ? " " : ", ") + (bare_key(key) ? key : quoted_string(key)) + " = " + toml_text(v);
      first = false;
    }
    return s + (first ? "}" : " }");
  }
  std::ostringstream os;  // dates and times: toml++'s own form is TOML
  n.visit([&](auto&& x) { os << x; });
  return os.str();
}

std::string unquoted(const std::string& text) {
  if (text.size() >= 2 && (text.front() == '\'' || text.front() == '"') && text.back() == text.front())
    return text.substr(1, text.size() - 2);
  return text;
}

}  // namespace softservo::host
