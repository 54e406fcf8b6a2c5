#pragma once
// Scenario configuration: a YAML document with `--set a.b.c=value` overrides, presets, and errors
// that name the file, line and key path. Every key a component reads is recorded; after all
// components have parsed their sections, check_unused() reports any key nobody read (a typo).
//
//   Config cfg = Config::load_file("scenarios/mine.yaml", {"radar.doppler_sigma_mps=0.05"});
//   ConfigNode radar = cfg.root().section_with_preset("radar", "radar");  // merges presets/radar/<preset>.yaml
//   double sigma = radar.get_in("doppler_sigma_mps", 0.01, 0.0, 10.0);
//   cfg.check_unused();
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "sim/error.hpp"

namespace raydar {

namespace detail {
struct ConfigDoc;
}

class ConfigNode {
 public:
  ConfigNode() = default;

  // Dotted path of this node from the document root ("" for the root).
  const std::string& path() const { return path_; }
  bool has(std::string_view key) const;
  // Keys present in this map (after preset merge), in document order.
  std::vector<std::string> keys() const;
  // A nested section; an absent key gives an empty section where every get() returns its default.
  ConfigNode section(std::string_view key) const;
  // A section whose `preset: NAME` key pulls defaults from scenarios/presets/<kind>/NAME.yaml; the
  // user's keys override the preset's, and a user key the preset does not know is an error.
  ConfigNode section_with_preset(std::string_view key, std::string_view kind, std::string_view default_preset = "") const;
  // Name of the preset merged into this section ("" if none).
  const std::string& preset() const { return preset_; }

  // Typed reads. T: bool, int, std::int64_t, std::uint64_t, double, std::string, std::vector<double>,
  // std::vector<std::string>, std::vector<std::uint64_t> (get only; each element read as a std::uint64_t),
  // std::vector<std::vector<double>> (a list of lists of finite numbers, e.g. `path: [[0, 1, 0], [5, 1, 0]]`). A value of the wrong type is an error naming file, line and key.
  template <class T>
  T get(std::string_view key, const T& fallback) const;
  template <class T>
  T require(std::string_view key) const;
  // A number in [lo, hi].
  double get_in(std::string_view key, double fallback, double lo, double hi) const;
  std::int64_t get_int_in(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  // A list of sections (`key: [{...}, {...}]`); element i has the path "key[i]".
  std::vector<ConfigNode> section_list(std::string_view key) const;
  // A list whose elements are scalars or sections (`methods: [ekf, {id: x, ...}]`); element i has
  // the path "key[i]" and is a section, or a scalar read with scalar().
  std::vector<ConfigNode> element_list(std::string_view key) const;
  // This node's value when it is a scalar (an element of element_list), else nullopt.
  std::optional<std::string> scalar() const;
  // The value of `key` as YAML text (a scalar as written, a list or map in flow style), for
  // passing on as a `--set` override; "" when absent.
  std::string get_yaml(std::string_view key) const;
  // Each element of the list `key` as get_yaml gives it; empty when absent; a value that is not a
  // list is an error naming the key.
  std::vector<std::string> get_yaml_list(std::string_view key) const;
  // A file path: relative paths are taken relative to the folder of the scenario file that holds
  // the key (so a scenario and its data move together), or to the top-level `files_dir` when the
  // document has one (a sweep's copy of its base scenario points back to the original's folder so),
  // or to the working folder for a `--set` override; "" when absent. An empty string value is an
  // error naming the key.
  std::string get_path(std::string_view key) const;
  // One of `allowed`.
  std::string get_enum(std::string_view key, const std::string& fallback, const std::vector<std::string>& allowed) const;

  // "<file>:<line>: <path.key>: <message>" as a UsageError.
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  // Where a key was written: "file:line", "--set path=value", or the preset file.
  std::string where(std::string_view key) const;

 private:
  friend class Config;
  ConfigNode(std::shared_ptr<detail::ConfigDoc> doc, YAML::Node node, std::string path);
  YAML::Node lookup(std::string_view key) const;  // marks the key as read
  std::string key_path(std::string_view key) const;
  std::vector<ConfigNode> elements(std::string_view key, bool scalars_too) const;

  std::shared_ptr<detail::ConfigDoc> doc_;
  YAML::Node node_;
  std::string path_;
  std::string preset_;
  std::string preset_file_;
};

class Config {
 public:
  // Loads a YAML file and applies `key.path=value` overrides (values parsed as YAML).
  static Config load_file(const std::string& path, const std::vector<std::string>& overrides = {});
  static Config from_string(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides = {});

  ConfigNode root() const;
  const std::string& file() const;
  // Throws UsageError listing every key of the document (and overrides) that no component read,
  // skipping the top-level sections named in `except` (checked later, once they are read).
  void check_unused(const std::vector<std::string>& except = {}) const;
  // The document with presets resolved and overrides applied, as read so far (scenario.resolved.yaml).
  std::string resolved_yaml() const;
  // Applies one more override after loading.
  void set(const std::string& assignment);

 private:
  std::shared_ptr<detail::ConfigDoc> doc_;
};

// Presets compiled into the binary from scenarios/presets/<kind>/<name>.yaml.
std::optional<std::string_view> preset_text(std::string_view kind, std::string_view name);
std::vector<std::string> preset_names(std::string_view kind);

}  // namespace raydar
