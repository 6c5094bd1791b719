#include "config/key_depth.hpp"

#include "config/source_location.hpp"

#include <fmt/format.h>

namespace softservo::host {

namespace {

// Walks the text once. A key starts a line (a header or key = value, when
// no array or inline table is open) and follows '{' or ',' inside an inline
// table; its dots are counted until '=' or the header's ']'. Dots in
// values (1.5) are never counted.
class KeyDepthScanner {
 public:
  KeyDepthScanner(const std::string& text, const std::string& name, bool starts_in_value)
      : text_(text), name_(name), in_key_(!starts_in_value) {}

  void run() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        newline();
        continue;
      }
      if (c == '"' || c == '\'') {
        skip_string(c);
        continue;
      }
      if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') advance();
        continue;
      }
      if (in_key_)
        key_char(c);
      else
        value_char(c);
      advance();
    }
  }

 private:
  void advance() {
    ++i_;
    ++col_;
  }
  void newline() {
    ++i_;
    ++line_;
    col_ = 1;
    if (open_.empty()) start_key();  // a new line starts with a key or a header (or nothing)
  }
  void start_key() {
    in_key_ = true;
    depth_ = 1;
  }
  void key_char(char c) {
    if (c == '.') {
      if (++depth_ > kMaxKeyDepth)
        throw LocatedError(SourceLoc{name_, line_, col_},
                           fmt::format("a key nested deeper than {} levels (tables within tables); no pipeline key "
                                       "needs more than a few",
                                       kMaxKeyDepth));
    } else if (c == '=' || c == ']' || c == '}') {
      in_key_ = false;  // the value, or what follows a header, is not a key
      if (c == '}') value_char(c);
    }
  }
  void value_char(char c) {
    if (c == '[' || c == '{') {
      if (open_.size() >= kMaxOpen) return;  // the parser refuses this depth itself
      open_.push_back(c);
      if (c == '{') start_key();
    } else if (c == ']' || c == '}') {
      if (!open_.empty()) open_.pop_back();
    } else if (c == ',' && !open_.empty() && open_.back() == '{') {
      start_key();
    }
  }
  // Skips a quoted key or string value, single- or multi-line.
  void skip_string(char quote) {
    const bool multi = text_.compare(i_, 3, std::string(3, quote)) == 0;
    const std::size_t open = multi ? 3 : 1;
    for (std::size_t k = 0; k < open; ++k) advance();
    while (i_ < text_.size()) {
      if (multi ? text_.compare(i_, 3, std::string(3, quote)) == 0 : text_[i_] == quote) {
        for (std::size_t k = 0; k < open; ++k) advance();
        return;
      }
      if (text_[i_] == '\\' && quote == '"' && i_ + 1 < text_.size() && text_[i_ + 1] != '\n') advance();
      if (text_[i_] == '\n') {
        if (!multi) return;  // an unterminated string: the parser says so
        ++i_;
        ++line_;
        col_ = 1;
        continue;
      }
      advance();
    }
  }

  static constexpr std::size_t kMaxOpen = 1024;

  const std::string& text_;
  const std::string& name_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
  bool in_key_;
  int depth_ = 1;
  std::string open_;  // the '[' and '{' of values not yet closed
};

}  // namespace

void check_key_depth(const std::string& text, const std::string& name, bool starts_in_value) {
  KeyDepthScanner(text, name, starts_in_value).run();
}

}  // namespace softservo::host
