#include "sim/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "sim/input_file.hpp"

namespace raydar {
namespace detail {

struct ConfigDoc {
  std::string file;
  YAML::Node root;                            // the user's document after overrides
  std::set<std::string> read;                 // dotted paths a component read
  std::map<std::string, std::string> origin;  // dotted path → "--set ..." for overridden keys
  std::map<std::string, YAML::Node> resolved; // section path → merged (preset + user) node
};

}  // namespace detail

namespace {

std::string join(const std::string& a, std::string_view b) {
  return a.empty() ? std::string(b) : a + "." + std::string(b);
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Deep copy so that overrides and merges never alias the source document.
YAML::Node deep_copy(const YAML::Node& n) { return YAML::Clone(n); }

// user keys over preset keys, recursively for maps.
YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over || over.IsNull()) return deep_copy(base);
  if (!base || !base.IsMap() || !over.IsMap()) return deep_copy(over);
  YAML::Node out = deep_copy(base);
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    out[k] = merge(base[k], it->second);
  }
  return out;
}

template <class T>
const char* type_name();
template <> const char* type_name<bool>() { return "a boolean (true/false)"; }
template <> const char* type_name<int>() { return "an integer"; }
template <> const char* type_name<std::int64_t>() { return "an integer"; }
template <> const char* type_name<std::uint64_t>() { return "a non-negative integer"; }
template <> const char* type_name<double>() { return "a number"; }
template <> const char* type_name<std::string>() { return "a string"; }
template <> const char* type_name<std::vector<double>>() { return "a list of numbers"; }
template <> const char* type_name<std::vector<std::string>>() { return "a list of strings"; }
template <> const char* type_name<std::vector<std::uint64_t>>() { return "a list of non-negative integers"; }
template <> const char* type_name<std::vector<std::vector<double>>>() { return "a list of lists of numbers"; }

template <class T>
bool convert(const YAML::Node& n, T& out) {
  try {
    if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>> ||
                  std::is_same_v<T, std::vector<std::uint64_t>>) {
      if (!n.IsSequence()) return false;
      out.clear();
      for (const auto& e : n) {
        if (!e.IsScalar()) return false;
        out.push_back(e.as<typename T::value_type>());
      }
      return true;
    } else if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>) {
      if (!n.IsSequence()) return false;
      out.clear();
      for (const auto& row : n) {
        if (!row.IsSequence()) return false;
        auto& values = out.emplace_back();
        for (const auto& e : row) {
          if (!e.IsScalar()) return false;
          values.push_back(e.as<double>());
          if (!std::isfinite(values.back())) return false;
        }
      }
      return true;
    } else {
      if (!n.IsScalar()) return false;
      if constexpr (std::is_same_v<T, std::string>) {
        out = n.Scalar();
      } else {
        out = n.as<T>();
      }
      if constexpr (std::is_same_v<T, double>) return std::isfinite(out);
      return true;
    }
  } catch (const YAML::Exception&) {
    return false;
  }
}

// Every map key is a plain name, written once: yaml-cpp accepts a key that is a map, a list, a
// tagged null (`{!!x: 1}`) or a repeated name, and later lookups would either throw its own "bad
// conversion" without a file name or silently read the first of two values. Aliases are shared,
// not copied, by yaml-cpp, so the walk is bounded in nodes and depth (an alias bomb or a
// pathological nesting fails here, with the file named, instead of in a later walk).
void check_keys(const YAML::Node& n, const std::string& path, const std::string& where, int depth, std::size_t& budget) {
  constexpr int kMaxDepth = 64;
  if (depth > kMaxDepth) throw UsageError(where + ": " + path + ": nested deeper than " + std::to_string(kMaxDepth) + " levels");
  if (budget == 0) throw UsageError(where + ": more than a million YAML nodes (after aliases): not a scenario");
  --budget;
  const auto line_of = [&](const YAML::Node& k) {
    return k.Mark().line >= 0 ? where + ":" + std::to_string(k.Mark().line + 1) : where;
  };
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) check_keys(n[i], path + "[" + std::to_string(i) + "]", where, depth + 1, budget);
  } else if (n.IsMap()) {
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      // A copy: yaml-cpp's iterator hands out a temporary pair, so a reference would dangle.
      const YAML::Node k = it->first;
      if (!k.IsScalar() || (k.Tag() != "?" && k.Tag() != "!" && k.Tag() != "tag:yaml.org,2002:str"))
        throw UsageError(line_of(k) + ": " + (path.empty() ? "<top level>" : path) +
                         ": a key must be a plain name (not a list, a map, an empty or a tagged key)");
      const std::string name = k.Scalar();
      const std::string kp = join(path, name);
      if (!seen.insert(name).second) throw UsageError(line_of(k) + ": " + kp + ": key written twice");
      check_keys(it->second, kp, where, depth + 1, budget);
    }
  }
}

void check_keys(const YAML::Node& root, const std::string& where) {
  std::size_t budget = 1'000'000;
  check_keys(root, "", where, 0, budget);
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<detail::ConfigDoc> doc, YAML::Node node, std::string path)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)) {}

std::string ConfigNode::key_path(std::string_view key) const { return join(path_, key); }

bool ConfigNode::has(std::string_view key) const {
  return node_ && node_.IsMap() && node_[std::string(key)].IsDefined();
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_ || !node_.IsMap()) return out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.as<std::string>());
  return out;
}

YAML::Node ConfigNode::lookup(std::string_view key) const {
  if (doc_) doc_->read.insert(key_path(key));
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[std::string(key)];
}

std::string ConfigNode::where(std::string_view key) const {
  const std::string kp = key_path(key);
  const std::string user_file = doc_ ? doc_->file : std::string("<config>");
  if (doc_) {
    // An override of this key or of one of its parents.
    for (std::string p = kp;;) {
      auto it = doc_->origin.find(p);
      if (it != doc_->origin.end()) return it->second;
      const auto dot = p.rfind('.');
      if (dot == std::string::npos) break;
      p = p.substr(0, dot);
    }
    // The key as the user wrote it.
    YAML::Node u = doc_->root;
    bool found = true;
    for (const auto& part_in : split_path(kp)) {
      std::string part = part_in;
      long idx = -1;
      if (const auto b = part.find('['); b != std::string::npos) {
        idx = std::stol(part.substr(b + 1));
        part = part.substr(0, b);
      }
      if (!u || !u.IsMap() || !u[part].IsDefined()) {
        found = false;
        break;
      }
      u.reset(u[part]);
      if (idx >= 0) {
        if (!u.IsSequence() || std::size_t(idx) >= u.size()) {
          found = false;
          break;
        }
        u.reset(u[std::size_t(idx)]);
      }
    }
    if (found && u.Mark().line >= 0) return user_file + ":" + std::to_string(u.Mark().line + 1);
  }
  // A value that came from the preset.
  YAML::Node n = (node_ && node_.IsMap()) ? node_[std::string(key)] : YAML::Node();
  if (!preset_file_.empty() && n.IsDefined() && n.Mark().line >= 0)
    return preset_file_ + ":" + std::to_string(n.Mark().line + 1);
  if (node_ && node_.Mark().line >= 0 && preset_file_.empty()) return user_file + ":" + std::to_string(node_.Mark().line + 1);
  return user_file;
}

std::string ConfigNode::get_path(std::string_view key) const {
  if (!has(key)) return "";
  const std::string value = get<std::string>(key, "");
  if (value.empty()) fail(key, "an empty path (give a file, relative to the scenario file or absolute)");
  const std::filesystem::path p(value);
  if (p.is_absolute() || !doc_ || where(key).starts_with("--set")) return p.lexically_normal().string();
  std::filesystem::path base = std::filesystem::path(doc_->file).parent_path();
  if (const YAML::Node d = doc_->root.IsMap() ? doc_->root["files_dir"] : YAML::Node(); d && d.IsScalar())
    base /= d.Scalar();  // an absolute files_dir replaces the scenario's folder
  return (base / p).lexically_normal().string();
}

void ConfigNode::fail(std::string_view key, const std::string& message) const {
  throw UsageError(where(key) + ": " + key_path(key) + ": " + message);
}

ConfigNode ConfigNode::section(std::string_view key) const {
  YAML::Node n = lookup(key);
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail(key, "expected a section (a map of keys)");
  ConfigNode c(doc_, n.IsDefined() && !n.IsNull() ? n : YAML::Node(YAML::NodeType::Map), key_path(key));
  c.preset_file_ = preset_file_;
  return c;
}

ConfigNode ConfigNode::section_with_preset(std::string_view key, std::string_view kind,
                                           std::string_view default_preset) const {
  ConfigNode user = section(key);
  std::string name = user.get<std::string>("preset", std::string(default_preset));
  if (name.empty()) return user;
  const auto text = preset_text(kind, name);
  if (!text) {
    std::string allowed;
    for (const auto& p : preset_names(kind)) allowed += (allowed.empty() ? "" : ", ") + p;
    user.fail("preset", "unknown " + std::string(kind) + " preset '" + name + "' (allowed: " + allowed + ")");
  }
  const std::string preset_file = "scenarios/presets/" + std::string(kind) + "/" + name + ".yaml";
  YAML::Node base;
  try {
    base = YAML::Load(std::string(*text));
  } catch (const YAML::Exception& e) {
    throw UsageError(preset_file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!base.IsMap()) throw UsageError(preset_file + ": a preset must be a map of keys");
  // A user key that the preset does not define is a typo, unless it is a nested free-form map the
  // component reads itself; sections the preset defines as maps are merged key by key.
  std::function<void(const YAML::Node&, const YAML::Node&, const std::string&)> check =
      [&](const YAML::Node& u, const YAML::Node& b, const std::string& path) {
        if (!u.IsMap()) return;
        for (auto it = u.begin(); it != u.end(); ++it) {
          const std::string k = it->first.as<std::string>();
          if (path.empty() && k == "preset") continue;
          if (!b || !b.IsMap() || !b[k].IsDefined()) {
            std::vector<std::string> allowed;
            if (b && b.IsMap())
              for (auto jt = b.begin(); jt != b.end(); ++jt) allowed.push_back(jt->first.as<std::string>());
            std::string list;
            for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
            const std::string kp = join(user.path_, path.empty() ? k : path + "." + k);
            std::string loc = doc_ ? doc_->file : "";
            if (doc_) {
              auto o = doc_->origin.find(kp);
              if (o != doc_->origin.end()) loc = o->second;
              else if (it->first.Mark().line >= 0) loc += ":" + std::to_string(it->first.Mark().line + 1);
            }
            throw UsageError(loc + ": " + kp + ": unknown key for " + std::string(kind) + " preset '" + name +
                             "' (allowed: " + list + ")");
          }
          check(it->second, b[k], path.empty() ? k : path + "." + k);
        }
      };
  check(user.node_, base, "");
  YAML::Node merged = merge(base, user.node_);
  merged["preset"] = name;
  ConfigNode out(doc_, merged, user.path_);
  out.preset_ = name;
  out.preset_file_ = preset_file;
  if (doc_) doc_->resolved[user.path_] = merged;
  return out;
}

template <class T>
T ConfigNode::get(std::string_view key, const T& fallback) const {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  T out{};
  if (!convert(n, out)) {
    std::ostringstream os;
    os << "expected " << type_name<T>();
    if (n.IsScalar()) os << ", got '" << n.Scalar() << "'";
    fail(key, os.str());
  }
  return out;
}

template <class T>
T ConfigNode::require(std::string_view key) const {
  YAML::Node n = (node_ && node_.IsMap()) ? node_[std::string(key)] : YAML::Node();
  if (!n.IsDefined() || n.IsNull()) fail(key, std::string("required key is missing (") + type_name<T>() + ")");
  return get<T>(key, T{});
}

double ConfigNode::get_in(std::string_view key, double fallback, double lo, double hi) const {
  const double v = get<double>(key, fallback);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << v;
    fail(key, os.str());
  }
  return v;
}

std::int64_t ConfigNode::get_int_in(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
  const std::int64_t v = get<std::int64_t>(key, fallback);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "must be an integer in [" << lo << ", " << hi << "], got " << v;
    fail(key, os.str());
  }
  return v;
}

std::vector<ConfigNode> ConfigNode::section_list(std::string_view key) const {
  return elements(key, false);
}

std::vector<ConfigNode> ConfigNode::element_list(std::string_view key) const { return elements(key, true); }

std::vector<ConfigNode> ConfigNode::elements(std::string_view key, bool scalars_too) const {
  YAML::Node n = lookup(key);
  std::vector<ConfigNode> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, scalars_too ? "expected a list" : "expected a list of sections");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap() && !(scalars_too && n[i].IsScalar()))
      throw UsageError(where(key) + ": " + p + ": expected " + (scalars_too ? "a name or " : "") +
                       "a section (a map of keys)");
    if (doc_) doc_->read.insert(p);
    ConfigNode c(doc_, n[i], p);
    c.preset_file_ = preset_file_;
    out.push_back(c);
  }
  return out;
}

std::optional<std::string> ConfigNode::scalar() const {
  if (!node_ || !node_.IsScalar()) return std::nullopt;
  return node_.Scalar();
}

namespace {
// A scalar as written, a list or map in flow style.
std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter em;
  em << YAML::Flow << n;
  return em.c_str();
}
}  // namespace

std::string ConfigNode::get_yaml(std::string_view key) const {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return "";
  return yaml_text(n);
}

std::vector<std::string> ConfigNode::get_yaml_list(std::string_view key) const {
  YAML::Node n = lookup(key);
  std::vector<std::string> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "expected a list of values ([a, b, ...])");
  for (const YAML::Node& e : n) out.push_back(yaml_text(e));
  return out;
}

std::string ConfigNode::get_enum(std::string_view key, const std::string& fallback,
                                 const std::vector<std::string>& allowed) const {
  const std::string v = get<std::string>(key, fallback);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(key, "'" + v + "' is not allowed (allowed: " + list + ")");
  }
  return v;
}

template bool ConfigNode::get<bool>(std::string_view, const bool&) const;
template int ConfigNode::get<int>(std::string_view, const int&) const;
template std::int64_t ConfigNode::get<std::int64_t>(std::string_view, const std::int64_t&) const;
template std::uint64_t ConfigNode::get<std::uint64_t>(std::string_view, const std::uint64_t&) const;
template double ConfigNode::get<double>(std::string_view, const double&) const;
template std::string ConfigNode::get<std::string>(std::string_view, const std::string&) const;
template std::vector<double> ConfigNode::get<std::vector<double>>(std::string_view, const std::vector<double>&) const;
template std::vector<std::string> ConfigNode::get<std::vector<std::string>>(std::string_view,
                                                                          const std::vector<std::string>&) const;
template std::vector<std::uint64_t> ConfigNode::get<std::vector<std::uint64_t>>(std::string_view,
                                                                              const std::vector<std::uint64_t>&) const;
template std::vector<std::vector<double>> ConfigNode::get<std::vector<std::vector<double>>>(
    std::string_view, const std::vector<std::vector<double>>&) const;
template bool ConfigNode::require<bool>(std::string_view) const;
template int ConfigNode::require<int>(std::string_view) const;
template std::int64_t ConfigNode::require<std::int64_t>(std::string_view) const;
template std::uint64_t ConfigNode::require<std::uint64_t>(std::string_view) const;
template double ConfigNode::require<double>(std::string_view) const;
template std::string ConfigNode::require<std::string>(std::string_view) const;
template std::vector<double> ConfigNode::require<std::vector<double>>(std::string_view) const;
template std::vector<std::string> ConfigNode::require<std::vector<std::string>>(std::string_view) const;
template std::vector<std::vector<double>> ConfigNode::require<std::vector<std::vector<double>>>(std::string_view) const;

// ---------------------------------------------------------------------------------------------

Config Config::from_string(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  Config c;
  c.doc_ = std::make_shared<detail::ConfigDoc>();
  c.doc_->file = name;
  try {
    c.doc_->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw UsageError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (c.doc_->root.IsNull()) c.doc_->root = YAML::Node(YAML::NodeType::Map);
  if (!c.doc_->root.IsMap()) throw UsageError(name + ": a scenario must be a map of keys at the top level");
  check_keys(c.doc_->root, name);
  for (const auto& o : overrides) c.set(o);
  return c;
}

Config Config::load_file(const std::string& path, const std::vector<std::string>& overrides) {
  if (const std::string problem = input_file_problem(path); !problem.empty())
    throw UsageError(path + ": cannot read scenario file: " + problem);
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path, overrides);
}

void Config::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set " + assignment + ": expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw UsageError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  check_keys(v, "--set " + assignment);
  const auto parts = split_path(path);
  for (const auto& p : parts)
    if (p.empty()) throw UsageError("--set " + assignment + ": empty key in path '" + path + "'");
  YAML::Node cur = doc_->root;
  std::string sofar;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    sofar = join(sofar, parts[i]);
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    } else if (!next.IsMap()) {
      throw UsageError("--set " + assignment + ": '" + sofar + "' is not a section");
    }
    cur.reset(next);
  }
  cur[parts.back()] = v;
  doc_->origin[path] = "--set " + assignment;
}

ConfigNode Config::root() const { return ConfigNode(doc_, doc_->root, ""); }
const std::string& Config::file() const { return doc_->file; }

void Config::check_unused(const std::vector<std::string>& except) const {
  std::vector<std::string> unused;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n, const std::string& path) {
    if (!n.IsMap()) return;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      const std::string kp = join(path, k);
      if (path.empty() && std::find(except.begin(), except.end(), k) != except.end()) continue;
      if (!doc_->read.count(kp)) {
        std::string loc = doc_->file;
        auto o = doc_->origin.find(kp);
        if (o != doc_->origin.end()) loc = o->second;
        else if (it->first.Mark().line >= 0) loc += ":" + std::to_string(it->first.Mark().line + 1);
        unused.push_back(loc + ": unknown key '" + kp + "'");
        continue;
      }
      if (it->second.IsSequence()) {
        for (std::size_t i = 0; i < it->second.size(); ++i)
          if (it->second[i].IsMap() && doc_->read.count(kp + "[" + std::to_string(i) + "]"))
            walk(it->second[i], kp + "[" + std::to_string(i) + "]");
        continue;
      }
      walk(it->second, kp);
    }
  };
  walk(doc_->root, "");
  if (unused.empty()) return;
  std::string msg;
  for (const auto& u : unused) msg += (msg.empty() ? "" : "\n") + u;
  throw UsageError(msg);
}

std::string Config::resolved_yaml() const {
  YAML::Node out = YAML::Clone(doc_->root);
  for (const auto& [path, node] : doc_->resolved) {
    const auto parts = split_path(path);
    YAML::Node cur = out;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node next = cur[parts[i]];
      cur.reset(next);
    }
    cur[parts.back()] = node;
  }
  YAML::Emitter em;
  em << out;
  return std::string(em.c_str()) + "\n";
}

}  // namespace raydar
