// The component tables of a pipeline file, one kind per row of
// softservo/kinds.hpp ([camera], [[features]], [[robots]], ...): each names
// its component with `plugin = "..."` and is validated against the
// parameters that component declares, plus the keys the host reads there.
#pragma once

#include "config/pipeline_config.hpp"
#include "softservo/params.hpp"

#include <toml++/toml.h>

#include <string>
#include <vector>

namespace softservo::host {

class Registry;
class TableResolver;

// Resolves every component table of `root` into cfg (cfg.world ...
// cfg.observers), kind by kind in the kinds table's order, each array in
// file order. The top-level tables have been checked: each has its shape,
// and every required one is there. Throws LocatedError: no `plugin` key, a
// component that does not exist or is of another kind (answered from the
// registry's index), a required array that is empty, or anything the
// TableResolver finds in the table.
void resolve_component_tables(toml::table& root, const Registry& registry, TableResolver& resolver,
                              PipelineConfig& cfg);

// The keys the host reads in every table of `kind` besides `plugin`,
// declared like parameters (the [[features]] points and target); empty for
// most kinds. Their names are the kind's KindRow::host_keys.
const std::vector<ParamSpec>& host_keys(Kind kind);

// How the pipeline file writes a kind's table: "[camera]", "[[features]]".
std::string table_header(const KindRow& row);

}  // namespace softservo::host
