// Parameter declarations: range descriptions, value checks and rendering.
#include "softservo/params.hpp"

#include "softservo/settings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace softservo {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Double:
      return "float";
    case ParamType::String:
      return "string";
    case ParamType::Doubles:
      return "float[]";
    case ParamType::Ints:
      return "int[]";
    case ParamType::Strings:
      return "string[]";
    case ParamType::Matrix:
      return "float[][]";
  }
  return "?";
}

namespace {

std::string number_text(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(12);
  os << x;
  std::string s = os.str();
  // TOML needs a dot (or exponent) for a float.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

template <class T, class F>
std::string join(const std::vector<T>& v, F&& f) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + f(v[i]);
  return out + "]";
}

}  // namespace

std::string to_string(const Value& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return number_text(d); }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const Doubles& d) const { return join(d, number_text); }
    std::string operator()(const Ints& d) const {
      return join(d, [](std::int64_t i) { return std::to_string(i); });
    }
    std::string operator()(const Strings& d) const { return join(d, quoted); }
    std::string operator()(const Rows& r) const {
      return join(r, [](const Doubles& row) { return join(row, number_text); });
    }
  };
  return std::visit(Visitor{}, v);
}

std::string ParamSpec::describe_range() const {
  if (!allowed_.empty()) {
    std::string s = "one of: ";
    for (std::size_t i = 0; i < allowed_.size(); ++i) s += (i ? ", " : "") + allowed_[i];
    return s;
  }
  if (!has_bounds()) return "any";
  if (hi_ == kInf) return std::string(lo_inclusive_ ? ">= " : "> ") + number_text(lo_);
  if (lo_ == -kInf) return std::string(hi_inclusive_ ? "<= " : "< ") + number_text(hi_);
  return std::string(lo_inclusive_ ? "[" : "(") + number_text(lo_) + ", " + number_text(hi_) +
         (hi_inclusive_ ? "]" : ")");
}

std::string ParamSpec::check_number(double x) const {
  // NaN is never a value; ±inf is, where the range admits it ("no limit").
  if (std::isnan(x)) return "must be a number, got nan";
  bool lo_ok = lo_inclusive_ ? x >= lo_ : x > lo_;
  bool hi_ok = hi_inclusive_ ? x <= hi_ : x < hi_;
  if (lo_ok && hi_ok) return {};
  std::string range = describe_range();
  return "must be " + (range.front() == '[' || range.front() == '(' ? "in " + range : range) + ", got " +
         number_text(x);
}

std::string ParamSpec::check(const Value& v) const {
  auto type_error = [&] { return std::string("must be of type ") + to_string(type_) + ", got " + to_string(v); };
  auto size_error = [&](std::size_t n) -> std::string {
    if (size_ >= 0 && n != static_cast<std::size_t>(size_))
      return "must have " + std::to_string(size_) + " elements, got " + std::to_string(n);
    return {};
  };
  auto check_string = [&](const std::string& s) -> std::string {
    if (allowed_.empty() || std::find(allowed_.begin(), allowed_.end(), s) != allowed_.end()) return {};
    return "must be " + describe_range() + ", got " + quoted(s);
  };
  switch (type_) {
    case ParamType::Bool:
      return std::holds_alternative<bool>(v) ? std::string() : type_error();
    case ParamType::Int:
      if (auto* i = std::get_if<std::int64_t>(&v)) return check_number(static_cast<double>(*i));
      return type_error();
    case ParamType::Double:
      if (auto* i = std::get_if<std::int64_t>(&v)) return check_number(static_cast<double>(*i));
      if (auto* d = std::get_if<double>(&v)) return check_number(*d);
      return type_error();
    case ParamType::String:
      if (auto* s = std::get_if<std::string>(&v)) return check_string(*s);
      return type_error();
    case ParamType::Doubles: {
      Doubles xs;
      if (auto* d = std::get_if<Doubles>(&v))
        xs = *d;
      else if (auto* i = std::get_if<Ints>(&v))
        xs.assign(i->begin(), i->end());
      else
        return type_error();
      // One for all or one each: an empty array is neither (and would lift a limit).
      if (scalar_ok_ && xs.empty()) return "must have 1 value (for all coordinates) or one per coordinate, got none";
      if (!(scalar_ok_ && xs.size() == 1))
        if (auto e = size_error(xs.size()); !e.empty()) return e;
      for (double x : xs)
        if (auto e = check_number(x); !e.empty()) return "every element " + e;
      return {};
    }
    case ParamType::Ints:
      if (auto* i = std::get_if<Ints>(&v)) {
        if (auto e = size_error(i->size()); !e.empty()) return e;
        for (auto x : *i)
          if (auto e = check_number(static_cast<double>(x)); !e.empty()) return "every element " + e;
        return {};
      }
      return type_error();
    case ParamType::Strings:
      if (auto* s = std::get_if<Strings>(&v)) {
        if (auto e = size_error(s->size()); !e.empty()) return e;
        for (auto& x : *s)
          if (auto e = check_string(x); !e.empty()) return "every element " + e;
        return {};
      }
      return type_error();
    case ParamType::Matrix:
      if (auto* r = std::get_if<Rows>(&v)) {
        if (auto e = size_error(r->size()); !e.empty()) return e;
        for (auto& row : *r) {
          if (row.size() != r->front().size()) return "must have rows of equal length";
          for (double x : row)
            if (auto e = check_number(x); !e.empty()) return "every element " + e;
        }
        return {};
      }
      return type_error();
  }
  return type_error();
}

// The deprecated readers are the settings struct's reader, by name.
double Params::get_double(const std::string& name) const { return detail::Access::number(*this, name); }

Doubles Params::get_doubles(const std::string& name) const { return detail::Access::numbers(*this, name); }

}  // namespace softservo
