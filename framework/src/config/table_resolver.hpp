// Validation of one table of the pipeline file against the parameters
// declared for it (a component's, or one of the host's own tables).
#pragma once

#include "config/pipeline_config.hpp"
#include "config/source_location.hpp"
#include "softservo/params.hpp"

#include <toml++/toml.h>

#include <map>
#include <string>
#include <vector>

namespace softservo::host {

class TableResolver {
 public:
  // `file` names the pipeline file in messages; `warnings` collects one
  // "warning: ..." line per deprecated key; `tables` records every table
  // resolved, in order (PipelineConfig::tables).
  TableResolver(std::string file, std::vector<std::string>& warnings, std::vector<ResolvedTable>& tables);

  // Fills `params` and `locations` from `table`; inserts the defaults into
  // `table` so the resolved document is complete. `reserved` keys are
  // skipped (the caller reads them). `what` names the table in messages
  // ("[safety]", "[controller] (passivity)"). Throws LocatedError at the
  // offending key: unknown (with a "did you mean"), of the wrong type, out
  // of range or set, a required key missing (at the table), a deprecated
  // name given together with its current one.
  void resolve(toml::table& table, const std::vector<ParamSpec>& specs, const std::vector<std::string>& reserved,
               const std::string& what, Params& params, std::map<std::string, SourceLoc>& locations);

  const std::string& file() const { return file_; }

 private:
  SourceLoc located(const std::string& key, const toml::node& node) const;
  void rename_deprecated(toml::table& table, const std::vector<ParamSpec>& specs, const std::string& what);

  std::string file_;
  std::vector<std::string>& warnings_;
  std::vector<ResolvedTable>& tables_;
  std::map<std::string, SourceLoc> moved_;  // current name -> where the deprecated one was
};

// Reads settings out of resolved values: a value that passed its declaration
// but does not fit its member (an index beyond int) throws ConfigError
// naming the key, which is rethrown as LocatedError at that key (or at the
// table, for a key not written).
template <class Read>
auto read_located(const std::map<std::string, SourceLoc>& locations, const SourceLoc& table, Read&& read) {
  try {
    return read();
  } catch (const ConfigError& e) {
    auto it = locations.find(e.key());
    throw LocatedError(it == locations.end() ? table : it->second, e.what());
  }
}

}  // namespace softservo::host
