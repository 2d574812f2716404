#include "asvnav/io/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace asvnav::io {

YamlMap YamlMap::load_file(const std::string& path) {
  std::ifstream f(path);
  if (!f)
    throw FileError("cannot open configuration file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return load_string(ss.str(), path);
}

YamlMap YamlMap::load_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw ConfigError(name + ": expected a mapping at the top level");
  return YamlMap(root, name, "");
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string YamlMap::where(const std::string& key) const {
  int line = node_.Mark().line;
  if (!key.empty()) {
    for (const auto& kv : node_) {
      if (kv.first.as<std::string>() == key) {
        line = kv.first.Mark().line;
        break;
      }
    }
  }
  const std::string full = prefix_.empty() ? key : (key.empty() ? prefix_ : prefix_ + "." + key);
  return file_ + ":" + std::to_string(line + 1) + ": key '" + full + "'";
}

void YamlMap::fail(const std::string& key, const std::string& msg) const {
  throw ConfigError(where(key) + ": " + msg);
}

bool YamlMap::has(const std::string& key) const {
  return node_[key].IsDefined();
}

YAML::Node YamlMap::child(const std::string& key, bool required) {
  used_.insert(key);
  YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) {
    if (required) {
      const std::string full = prefix_.empty() ? key : prefix_ + "." + key;
      throw ConfigError(file_ + ":" + std::to_string(node_.Mark().line + 1) +
                        ": missing required key '" + full + "'");
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return n;
}

double YamlMap::to_double(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar())
    fail(key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v))
    fail(key, "value must be finite, got '" + n.Scalar() + "'");
  return v;
}

double YamlMap::get_double(const std::string& key) {
  return to_double(child(key, true), key);
}

double YamlMap::get_double(const std::string& key, double fallback) {
  YAML::Node n = child(key, false);
  return n.IsDefined() ? to_double(n, key) : fallback;
}

double YamlMap::get_double_in(const std::string& key, double lo, double hi) {
  const double v = get_double(key);
  if (v < lo || v > hi)
    fail(key, "value " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  return v;
}

double YamlMap::get_double_in(const std::string& key, double lo, double hi, double fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return get_double_in(key, lo, hi);
}

double YamlMap::get_positive(const std::string& key) {
  const double v = get_double(key);
  if (!(v > 0.0))
    fail(key, "value must be positive, got " + std::to_string(v));
  return v;
}

double YamlMap::get_positive(const std::string& key, double fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return get_positive(key);
}

long long YamlMap::get_int(const std::string& key) {
  YAML::Node n = child(key, true);
  if (!n.IsScalar())
    fail(key, "expected an integer");
  try {
    return n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got '" + n.Scalar() + "'");
  }
}

long long YamlMap::get_int(const std::string& key, long long fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return get_int(key);
}

long long YamlMap::get_int_in(const std::string& key, long long lo, long long hi,
                              long long fallback) {
  const long long v = get_int(key, fallback);
  if (v < lo || v > hi)
    fail(key, "value " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  return v;
}

bool YamlMap::get_bool(const std::string& key) {
  YAML::Node n = child(key, true);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
}

bool YamlMap::get_bool(const std::string& key, bool fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return get_bool(key);
}

std::string YamlMap::get_string(const std::string& key) {
  YAML::Node n = child(key, true);
  if (!n.IsScalar())
    fail(key, "expected a string");
  return n.Scalar();
}

std::string YamlMap::get_string(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return get_string(key);
}

std::string YamlMap::get_choice(const std::string& key, const std::vector<std::string>& choices,
                                const std::string& fallback) {
  const std::string v = get_string(key, fallback);
  for (const auto& c : choices)
    if (c == v)
      return v;
  std::string list;
  for (const auto& c : choices)
    list += (list.empty() ? "" : ", ") + c;
  fail(key, "'" + v + "' is not one of: " + list);
}

std::vector<std::string> YamlMap::get_choices(const std::string& key,
                                              const std::vector<std::string>& choices,
                                              const std::vector<std::string>& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  YAML::Node s = child(key, true);
  if (!s.IsSequence())
    fail(key, "expected a list of names");
  std::string list;
  for (const auto& c : choices)
    list += (list.empty() ? "" : ", ") + c;
  std::vector<std::string> out;
  for (const auto& e : s) {
    if (!e.IsScalar())
      fail(key, "expected a list of names");
    const std::string v = e.as<std::string>();
    if (std::find(choices.begin(), choices.end(), v) == choices.end())
      fail(key, "'" + v + "' is not one of: " + list);
    out.push_back(v);
  }
  return out;
}

std::vector<double> YamlMap::get_doubles(const std::string& key, std::size_t n) {
  YAML::Node s = child(key, true);
  if (!s.IsSequence())
    fail(key, "expected a list of numbers");
  if (n != 0 && s.size() != n)
    fail(key, "expected " + std::to_string(n) + " numbers, got " + std::to_string(s.size()));
  std::vector<double> out;
  for (const auto& e : s)
    out.push_back(to_double(e, key));
  return out;
}

std::vector<double> YamlMap::get_doubles(const std::string& key, std::size_t n,
                                         const std::vector<double>& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return get_doubles(key, n);
}

YamlMap YamlMap::get_map(const std::string& key) {
  YAML::Node n = child(key, true);
  if (!n.IsMap())
    fail(key, "expected a mapping");
  return YamlMap(n, file_, prefix_.empty() ? key : prefix_ + "." + key);
}

std::optional<YamlMap> YamlMap::get_map_optional(const std::string& key) {
  if (!has(key)) {
    used_.insert(key);
    return std::nullopt;
  }
  return get_map(key);
}

std::vector<YamlMap> YamlMap::get_map_list(const std::string& key) {
  YAML::Node s = child(key, true);
  if (!s.IsSequence())
    fail(key, "expected a list");
  std::vector<YamlMap> out;
  std::size_t i = 0;
  for (const auto& e : s) {
    const std::string p =
        (prefix_.empty() ? key : prefix_ + "." + key) + "[" + std::to_string(i++) + "]";
    if (!e.IsMap())
      throw ConfigError(file_ + ":" + std::to_string(e.Mark().line + 1) + ": key '" + p +
                        "': expected a mapping");
    out.emplace_back(e, file_, p);
  }
  return out;
}

void YamlMap::finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!used_.count(k)) {
      const std::string full = prefix_.empty() ? k : prefix_ + "." + k;
      throw ConfigError(file_ + ":" + std::to_string(kv.first.Mark().line + 1) + ": unknown key '" +
                        full + "'");
    }
  }
}

} // namespace asvnav::io
