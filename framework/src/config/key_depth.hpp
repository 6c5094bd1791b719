// The depth of dotted keys in a pipeline file, checked before the TOML
// parser sees the text: toml++ recurses once per key segment, and a
// 50,000-deep table header ([a.a.a....b]) overflowed the stack (SIGSEGV)
// in validate and run alike. Arrays and inline tables are capped by the
// parser itself (TOML_MAX_NESTED_VALUES, a located syntax error).
#pragma once

#include <string>

namespace softservo::host {

// More segments than any pipeline key needs (the deepest in use is 3,
// world.camera.roll_deg), far fewer than would strain the stack.
constexpr int kMaxKeyDepth = 64;

// Throws LocatedError at `name`:line:col of the segment that goes deeper
// than kMaxKeyDepth in a table header or a key of a key = value line.
// Strings, comments and multi-line strings are skipped; anything else the
// parser reports itself. `starts_in_value`: the text is a value (the VALUE
// of --set KEY=VALUE), whose inline tables may have dotted keys too.
void check_key_depth(const std::string& text, const std::string& name, bool starts_in_value = false);

}  // namespace softservo::host
