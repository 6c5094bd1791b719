// A TOML value written back as compact TOML text: the VALUE of a
// `--set KEY=VALUE` override built from a study file, and the cell of that
// value in results.csv. Numbers take their shortest round-trip form
// (0.1, not 0.10000000000000001).
#pragma once

#include <string>

#include <toml++/toml.h>

namespace softservo::host {

std::string toml_text(const toml::node& value);

// The text without TOML string quotes, for labels ('broyden' -> broyden).
std::string unquoted(const std::string& toml_value_text);

}  // namespace softservo::host
