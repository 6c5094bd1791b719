// Dotted key paths of the pipeline file, as `--set` and study files write
// them: "world.camera.roll_deg", "features[0].target".
#pragma once

#include <string>
#include <vector>

namespace softservo::host {

// One step of a key path: a name, and an index when it selects an element
// of an array ("features[0]").
struct KeySegment {
  std::string name;
  int index = -1;  // array index, or -1
};

// Splits "features[0].target" into {"features", 0}, {"target", -1}. Throws
// Error naming the key on an empty name, a missing ']', an index that is not
// a non-negative integer, or a misplaced '.'.
std::vector<KeySegment> parse_key_path(const std::string& key);

}  // namespace softservo::host
