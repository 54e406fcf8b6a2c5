// The plan of a sweep: the sweep file read and checked (load_sweep), and OUT/plan.json.
#include "app/sweep/sweep.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "app/files.hpp"
#include "app/run.hpp"
#include "app/scenario.hpp"
#include "app/sweep/sweep_internal.hpp"
#include "sim/config.hpp"
#include "sim/error.hpp"
#include "sim/input_file.hpp"
#include "sim/rng.hpp"


namespace fs = std::filesystem;

namespace raydar {
using namespace sweep_detail;

namespace {

nlohmann::json plan_json(const SweepPlan& p) {
  nlohmann::json j;
  j["name"] = p.name;
  j["base_scenario"] = "base.yaml";
  j["metrics"] = p.metrics;
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : p.axes) axes.push_back({{"key", a.key}, {"values", a.values}});
  j["axes"] = axes;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : p.runs)
    runs.push_back({{"index", r.index}, {"point", r.point}, {"seed", r.seed}, {"values", r.values},
                    {"overrides", r.overrides}, {"dir", r.dir}});
  j["runs"] = runs;
  return j;
}

// load_sweep's steps, in the order of its checks.

// The sweep's name and base scenario; returns `base` as written (the errors name it).
std::string read_base(const ConfigNode& root, const fs::path& sweep_file, SweepPlan& p) {
  p.sweep_file = fs::absolute(sweep_file);
  p.name = root.get<std::string>("name", sweep_file.stem().string());
  check_sweep_name(root, p.name);
  const std::string base = root.require<std::string>("base");
  p.base_scenario = fs::absolute(sweep_file.parent_path() / base);
  // The readers' own rule (fs::exists would throw, unnamed, on a name too long for the system).
  if (const std::string problem = input_file_problem(p.base_scenario); !problem.empty())
    root.fail("base", "base scenario '" + p.base_scenario.string() + "' " + problem);
  return base;
}

// seeds: a count N (seeds 1…N) or an explicit list.
void read_seeds(const ConfigNode& root, SweepPlan& p) {
  const std::string seeds_yaml = root.get_yaml("seeds");
  if (seeds_yaml.empty() || seeds_yaml[0] != '[') {
    const std::int64_t n = root.get_int_in("seeds", 1, 1, 100000);
    for (std::int64_t s = 1; s <= n; ++s) p.seeds.push_back(std::uint64_t(s));
  } else {
    // The scenario's own rule for a seed (ConfigNode::get<std::uint64_t>), element by element.
    p.seeds = root.get<std::vector<std::uint64_t>>("seeds", {});
    if (p.seeds.empty()) root.fail("seeds", "the seed list is empty");
    std::vector<std::string> written;
    for (std::uint64_t s : p.seeds) written.push_back(std::to_string(s));
    check_distinct(root, "seeds", written, "seed");
  }
}

// The keys the sweep sets so far (the seed, the methods when named, `set`, the axes read): a
// later override must not overlap one of them.
std::vector<std::string> taken_keys(const SweepPlan& p) {
  std::vector<std::string> taken = {"seed"};
  if (!p.methods.empty()) taken.push_back("methods");
  for (const auto& f : p.fixed) taken.push_back(f.substr(0, f.find('=')));
  for (const auto& a : p.axes) taken.push_back(a.key);
  return taken;
}

// Methods, metrics and the overrides of every run (`set`); returns the design.
std::string read_metrics(const ConfigNode& root, SweepPlan& p) {
  p.methods = root.get<std::vector<std::string>>("methods", {});
  p.metrics = root.get<std::vector<std::string>>(
      "metrics", {"final_drift_pct", "ape_trans_m.rmse", "rpe_10m.trans_pct.median", "rpe_10m.rot_deg.median"});
  check_metric_paths(root, p.metrics);
  const std::string design = root.get_enum("design", "grid", {"grid", "random"});
  const ConfigNode fixed = root.section("set");
  for (const auto& k : fixed.keys()) {
    check_own_key(fixed, k, k, taken_keys(p));
    p.fixed.push_back(k + "=" + fixed.get_yaml(k));
  }
  return design;
}

// External methods (docs/YOUR_METHOD.md) run from their scenario's folder, but the runs read the
// copy OUT/base.yaml: so when the base lists any, every run gets the methods as an override in
// which each external entry carries its absolute workdir. A name the sweep's `methods:` gives is a
// built-in id or one of the base's external ids. A base that does not load is left to validate().
void pin_external_methods(SweepPlan& p) {
  Scenario base;
  try {
    base = load_scenario(p.base_scenario.string(), p.fixed);
  } catch (const UsageError&) {
    return;
  }
  if (base.external.empty()) return;
  std::vector<std::string> names = p.methods;
  if (names.empty()) {
    names = base.methods;
    for (const ExternalMethod& m : base.external) names.push_back(m.id);
  }
  for (std::string& n : names)
    for (const ExternalMethod& m : base.external)
      if (n == m.id) n = external_method_yaml(m);
  p.methods = names;
}

void read_axes(const ConfigNode& root, const std::string& design, SweepPlan& p) {
  const auto axes = root.section_list("axes");
  if (axes.empty()) root.fail("axes", "a sweep needs at least one axis");
  for (const auto& a : axes) {
    SweepAxis ax;
    ax.key = a.require<std::string>("key");
    check_own_key(a, "key", ax.key, taken_keys(p));
    if (a.has("values") && a.has("range")) a.fail("range", "give either values or range, not both");
    if (a.has("values")) {
      // Element by element from the parsed document: the text of the whole list, parsed again,
      // need not be YAML (a scalar holding bytes that are not UTF-8 made yaml-cpp throw, found by
      // libFuzzer).
      ax.values = a.get_yaml_list("values");
      if (ax.values.empty()) a.fail("values", "empty axis: give at least one value");
      check_distinct(a, "values", ax.values, "value");
    } else if (a.has("range")) {
      const ConfigNode r = a.section("range");
      ax.numeric = true;
      ax.lo = r.require<double>("from");
      ax.hi = r.require<double>("to");
      const std::int64_t steps = r.get_int_in("steps", 5, 1, 10000);
      if (design == "grid")
        for (std::int64_t i = 0; i < steps; ++i)
          ax.values.push_back(fmt_number(steps == 1 ? ax.lo : ax.lo + (ax.hi - ax.lo) * double(i) / double(steps - 1)));
      check_distinct(a, "range", ax.values, "value");
    } else {
      a.fail("values", "an axis needs values: [...] or range: {from, to, steps}");
    }
    p.axes.push_back(ax);
  }
}

// Points: the grid's cartesian product, or `samples` random draws.
std::vector<std::vector<std::string>> make_points(const ConfigNode& root, const std::string& design, SweepPlan& p) {
  std::vector<std::vector<std::string>> points;
  if (design == "grid") {
    points.push_back({});
    for (const auto& ax : p.axes) {
      std::vector<std::vector<std::string>> next;
      for (const auto& pt : points)
        for (const auto& v : ax.values) {
          auto q = pt;
          q.push_back(v);
          next.push_back(q);
        }
      points = next;
    }
  } else {
    const std::int64_t samples = root.get_int_in("samples", 10, 1, 100000);
    Rng rng = Rng::stream(root.get<std::uint64_t>("random_seed", 1), "sweep");
    for (std::int64_t i = 0; i < samples; ++i) {
      std::vector<std::string> pt;
      for (const auto& ax : p.axes)
        pt.push_back(ax.numeric ? fmt_number(rng.uniform(ax.lo, ax.hi)) : ax.values[rng.uniform_index(ax.values.size())]);
      points.push_back(pt);
    }
    for (auto& ax : p.axes)
      if (ax.numeric) ax.values.clear();
  }
  return points;
}

// The overrides of a run at these axis values: `set`, methods, the axes, the seed.
std::vector<std::string> run_overrides(const SweepPlan& p, const std::vector<std::string>& values, std::uint64_t seed) {
  std::vector<std::string> o = p.fixed;
  if (!p.methods.empty()) {
    std::string m = "methods=[";
    for (std::size_t i = 0; i < p.methods.size(); ++i) m += (i ? "," : "") + p.methods[i];
    o.push_back(m + "]");
  }
  for (std::size_t a = 0; a < p.axes.size(); ++a) o.push_back(p.axes[a].key + "=" + values[a]);
  o.push_back("seed=" + std::to_string(seed));
  return o;
}

// One run per (point, seed).
void build_runs(const std::vector<std::vector<std::string>>& points, SweepPlan& p) {
  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    for (std::uint64_t seed : p.seeds) {
      SweepRun r;
      r.index = p.runs.size();
      r.point = pi;
      r.seed = seed;
      r.values = points[pi];
      r.overrides = run_overrides(p, points[pi], seed);
      r.dir = run_dir_name(pi, seed);
      p.runs.push_back(r);
    }
  }
}

// Checks every validation point against the base scenario before anything runs.
void validate(const SweepPlan& p, const fs::path& sweep_file, const std::string& base) {
  for (const auto& v : validation_points(p, sweep_file)) {
    try {
      validate_scenario(p.base_scenario.string(), run_overrides(p, v.values, p.seeds.front()), v.build_world);
    } catch (const UsageError& e) {
      std::string point;
      for (std::size_t a = 0; a < p.axes.size(); ++a) point += (a ? ", " : "") + p.axes[a].key + "=" + v.values[a];
      throw UsageError(sweep_file.string() + ": the point " + point + " is not valid for base scenario " + base + ": " +
                       e.what());
    }
  }
}

}  // namespace

namespace sweep_detail {

std::vector<ValidationPoint> validation_points(const SweepPlan& p, const fs::path& sweep_file) {
  // What an axis contributes: every grid value; a random range's two ends.
  std::vector<std::vector<std::string>> values;
  for (const auto& ax : p.axes)
    values.push_back(ax.numeric && ax.values.empty() ? std::vector<std::string>{fmt_number(ax.lo), fmt_number(ax.hi)}
                                                     : ax.values);
  std::map<std::string, std::vector<std::size_t>> sections;  // top-level key → its axes
  for (std::size_t a = 0; a < p.axes.size(); ++a) sections[p.axes[a].key.substr(0, p.axes[a].key.find('.'))].push_back(a);
  std::vector<std::string> first;
  for (const auto& v : values) first.push_back(v.front());
  std::vector<ValidationPoint> out;
  std::set<std::vector<std::string>> seen;
  const auto add = [&](const std::vector<std::string>& v, bool world) {
    if (seen.insert(v).second) out.push_back({v, world});
  };
  add(first, true);  // the base scenario's world.* keys are checked once
  for (const auto& [section, axes] : sections) {
    std::vector<std::uint64_t> lengths;
    for (std::size_t a : axes) lengths.push_back(values[a].size());
    const auto n = checked_product(lengths);
    if (!n || *n > kMaxSweepRuns)
      throw UsageError(sweep_file.string() + ": the axes of section '" + section + "' have more than " +
                       std::to_string(kMaxSweepRuns) + " combinations (of their ends, for ranges) to check");
    std::vector<std::size_t> idx(axes.size(), 0);  // an odometer over the section's axes
    for (std::size_t k = 0; k < axes.size();) {
      std::vector<std::string> v = first;
      for (std::size_t j = 0; j < axes.size(); ++j) v[axes[j]] = values[axes[j]][idx[j]];
      add(v, section == "world");
      for (k = 0; k < axes.size() && ++idx[k] == values[axes[k]].size(); ++k) idx[k] = 0;
    }
  }
  return out;
}

// The runs read OUT/base.yaml: a copy that keeps its relative paths (a mesh, a trajectory) pointing
// at the original's folder through `files_dir` (ConfigNode::get_path), unless it sets its own.
static void copy_base_scenario(const fs::path& base, const fs::path& copy) {
  const std::vector<std::uint8_t> bytes = read_input_file(base);
  std::string text(bytes.begin(), bytes.end());
  if (!Config::load_file(base.string()).root().has("files_dir")) {
    YAML::Emitter e;
    e << YAML::BeginMap << YAML::Key << "files_dir" << YAML::Value << base.parent_path().string() << YAML::EndMap;
    if (!text.empty() && text.back() != '\n') text += "\n";
    text += "# added by raydar sweep: relative paths are relative to the base scenario's folder\n";
    text += std::string(e.c_str()) + "\n";
  }
  write_file_atomic(copy, text);
}

void prepare_out(const SweepPlan& plan, const fs::path& out) {
  fs::create_directories(out / "runs");
  const std::string text = plan_json(plan).dump(2) + "\n";
  const fs::path pj = out / "plan.json";
  if (fs::exists(pj)) {
    if (read_json(pj) != plan_json(plan))
      throw UsageError(out.string() + ": holds a different sweep (plan.json differs); choose another -o");
  } else {
    copy_base_scenario(plan.base_scenario, out / "base.yaml");
    fs::copy_file(plan.sweep_file, out / "sweep.yaml", fs::copy_options::overwrite_existing);
    write_file_atomic(pj, text);
  }
}

SweepPlan plan_from_json(const fs::path& out) {
  const nlohmann::json j = read_json(out / "plan.json");
  SweepPlan p;
  try {
    p.name = j.at("name");
    p.base_scenario = out / "base.yaml";
    p.metrics = j.at("metrics").get<std::vector<std::string>>();
    for (const auto& a : j.at("axes")) p.axes.push_back({a.at("key"), a.at("values").get<std::vector<std::string>>()});
    for (const auto& r : j.at("runs")) {
      SweepRun run;
      run.index = r.at("index");
      run.point = r.at("point");
      run.seed = r.at("seed");
      run.values = r.at("values").get<std::vector<std::string>>();
      run.overrides = r.at("overrides").get<std::vector<std::string>>();
      run.dir = r.at("dir");
      p.runs.push_back(run);
    }
  } catch (const nlohmann::json::exception& e) {
    throw DataError((out / "plan.json").string() + ": not a sweep plan: " + e.what());
  }
  // A run replaces its folder (--force): a plan.json edited to name any other folder is refused.
  check_run_dirs(out, p.runs);
  return p;
}

}  // namespace sweep_detail

SweepPlan load_sweep(const fs::path& sweep_file) {
  Config cfg = Config::load_file(sweep_file.string());
  const ConfigNode root = cfg.root();
  SweepPlan p;
  const std::string base = read_base(root, sweep_file, p);
  read_seeds(root, p);
  const std::string design = read_metrics(root, p);
  pin_external_methods(p);
  read_axes(root, design, p);
  std::vector<std::uint64_t> point_factors;  // the grid's axis lengths, or the sample count
  if (design == "grid")
    for (const auto& ax : p.axes) point_factors.push_back(ax.values.size());
  else
    point_factors.push_back(std::uint64_t(root.get_int_in("samples", 10, 1, 100000)));
  check_run_count(root, point_factors, p.seeds.size());
  const auto points = make_points(root, design, p);
  cfg.check_unused();
  build_runs(points, p);
  validate(p, sweep_file, base);
  return p;
}

}  // namespace raydar
