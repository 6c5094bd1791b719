#include "sweep/case_plan.hpp"

#include "cli/load.hpp"
#include "run/pipeline.hpp"
#include "sweep/fnv_hash.hpp"

#include <filesystem>
#include <map>

namespace softservo::host {

std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
                        std::string::npos)
    return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string PlannedRun::command() const {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + shell_quote(a);
  return s;
}

namespace {

std::string absolute(const std::string& p) { return std::filesystem::absolute(p).lexically_normal().string(); }

class Planner {
 public:
  Planner(const Study& study, const CommonOptions& common, std::string exe, const std::string& out_dir)
      : study_(study), common_(common), exe_(std::move(exe)), cases_dir_(absolute(out_dir) + "/cases") {}

  // Resolves and builds one pipeline; errors come back at the study's place.
  PlannedRun plan(const StudyCase& c, const std::vector<StudyOverride>& overrides, const std::string& what) {
    const StudyGroup& g = study_.groups[c.group];
    std::vector<std::string> texts;
    texts.reserve(overrides.size());
    for (const auto& o : overrides) texts.push_back(o.text());
    PlannedRun run;
    try {
      ConfigDocument doc = ConfigDocument::load(g.pipeline_path, texts);
      const Registry& registry = registry_for(doc.plugin_paths());
      PipelineConfig cfg = doc.resolve(registry);
      Pipeline p = Pipeline::build(cfg, registry);
      if (const int k = p.tracker->point_count(); k >= 0) p.check_points(cfg, k);
      run.config_hash = hex64(stable_hash(cfg.resolved_toml));
    } catch (const LocatedError& e) {
      // An override's error names "--set KEY=VALUE": point at that value in the study.
      for (const auto& o : overrides)
        if (e.where().file == "--set " + o.text())
          throw LocatedError(o.where, what + ": --set " + o.text() + ": " + e.bare_message());
      throw LocatedError(c.where, what + ": " + e.what());
    } catch (const std::exception& e) {
      throw LocatedError(c.where, what + ": " + e.what());
    }
    run.timeout_s = g.timeout_s > 0 ? g.timeout_s : study_.timeout_s;
    run.argv = {exe_, "run", absolute(g.pipeline_path), "--quiet"};
    for (const auto& dir : common_.plugin_paths) run.argv.insert(run.argv.end(), {"--plugin-path", absolute(dir)});
    for (const auto& t : texts) run.argv.insert(run.argv.end(), {"--set", t});
    return run;
  }

  void set_out(PlannedRun& run, const std::string& id) {
    run.id = id;
    // --force: the command, copied from results.csv or summary.md, re-runs
    // the case by hand into its directory, which holds the sweep's run of
    // it. The sweep itself starts each case in a directory it has emptied.
    run.argv.insert(run.argv.end(), {"--force", "--out", cases_dir_ + "/" + id});
  }

 private:
  // One registry per plugin search path: loading every library for each of
  // hundreds of cases would dominate the check.
  const Registry& registry_for(const std::vector<std::string>& config_paths) {
    auto& r = registries_[config_paths];
    if (!r) r = load_registry(common_, config_paths, false);
    return *r;
  }

  const Study& study_;
  const CommonOptions& common_;
  std::string exe_, cases_dir_;
  std::map<std::vector<std::string>, std::unique_ptr<Registry>> registries_;
};

}  // namespace

StudyPlan plan_study(const Study& study, const CommonOptions& common, const std::string& exe,
                     const std::string& out_dir, int shard, int shards) {
  Planner planner(study, common, exe, out_dir);
  StudyPlan plan;
  std::map<std::string, int> twin_by_hash;
  for (const auto& c : study.cases) {
    if (!in_shard(c.index, shard, shards)) continue;
    PlannedCase pc;
    pc.study_case = &c;
    pc.run = planner.plan(c, case_overrides(study, c), "case " + c.id);
    planner.set_out(pc.run, c.id);
    if (const auto twin_set = twin_overrides(study, c); !twin_set.empty()) {
      PlannedRun twin = planner.plan(c, twin_set, "oracle twin of case " + c.id);
      // Cases that differ only in what the oracle replaces (an estimator
      // gain, say) share one twin run.
      auto [it, fresh] = twin_by_hash.try_emplace(twin.config_hash, static_cast<int>(plan.twins.size()));
      if (fresh) {
        planner.set_out(twin, study.groups[c.group].name + "-oracle-" + twin.config_hash);
        plan.twins.push_back(std::move(twin));
      }
      pc.twin = it->second;
    }
    plan.cases.push_back(std::move(pc));
  }
  return plan;
}

}  // namespace softservo::host
