// `--set KEY=VALUE`: one override of the pipeline file, applied to its
// parsed TOML before anything is validated.
#pragma once

#include <toml++/toml.h>

#include <string>

namespace softservo::host {

// Applies one "KEY=VALUE" to `root`. KEY is a dotted path that may index
// arrays of tables (config/key_path.hpp); VALUE is a TOML value, or, when it
// is not valid TOML, a bare word taken as a string (controller.plugin=ibvs).
// Missing tables on the way are created; an array element must exist.
// Throws LocatedError at "--set KEY=VALUE" on anything else.
void apply_override(toml::table& root, const std::string& text);

}  // namespace softservo::host
