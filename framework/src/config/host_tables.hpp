// The parameters of the host's own tables ([task], [safety], [plugins]) and
// the keys the host reserves in component tables. Declared with the same
// ParamSpec as components, so validation, defaults and `inspect` are shared.
#pragma once

#include "config/pipeline_config.hpp"
#include "softservo/params.hpp"

#include <string>
#include <vector>

namespace softservo::host {

const std::vector<ParamSpec>& task_params();
const std::vector<ParamSpec>& safety_params();
const std::vector<ParamSpec>& plugins_params();
const std::vector<ParamSpec>& realtime_params();
const std::vector<ParamSpec>& progress_params();
const std::vector<ParamSpec>& filter_params();
// One [[faults]] element.
const std::vector<ParamSpec>& fault_params();

// The resolved values of those tables as plain settings (each table is
// declared once, bound to the members of its struct). They throw
// ConfigError naming the key on a value that does not fit its member (an
// index beyond int). fault_spec() also checks what the declarations cannot
// (a stiffness factor must be > 0) and throws LocatedError at `where`.
TaskSettings task_settings(const Params& p);
SafetySettings safety_settings(const Params& p);
FilterSettings filter_settings(const Params& p);
RealtimeSettings realtime_settings(const Params& p);
ProgressSettings progress_settings(const Params& p);
FaultSpec fault_spec(const Params& p, const SourceLoc& where);
// Keys every [[features]] table has besides its plugin's: points, target.
const std::vector<ParamSpec>& feature_host_params();
FeatureHostSettings feature_host_settings(const Params& p);

// The host's own top-level tables of a pipeline file, and whether each is an
// array of tables. The component tables ([camera], [[features]], ...) are
// the kinds' (softservo/kinds.hpp).
struct TopLevelTable {
  const char* name;
  bool array;
  bool required;
};
const std::vector<TopLevelTable>& top_level_tables();

}  // namespace softservo::host
