#pragma once
// Strict YAML reading for every config loader: unknown keys, missing keys, wrong types, NaN and
// out-of-range values are rejected with "FILE:LINE: key 'a.b': reason" (DESIGN.md, "Options").
#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "asvnav/core/error.h"

namespace asvnav::io {

/// One YAML mapping being read. Call finish() when done: it rejects keys that were not read.
class YamlMap {
public:
  /// Parses a file; throws FileError if it is absent, ConfigError if it is not valid YAML or
  /// not a mapping.
  static YamlMap load_file(const std::string& path);
  /// Parses YAML text (`name` is used in messages in place of a file name).
  static YamlMap load_string(const std::string& text, const std::string& name);

  YamlMap(YAML::Node node, std::string file, std::string prefix);

  bool has(const std::string& key) const;

  double get_double(const std::string& key);
  double get_double(const std::string& key, double fallback);
  /// A double with lo <= v <= hi.
  double get_double_in(const std::string& key, double lo, double hi);
  double get_double_in(const std::string& key, double lo, double hi, double fallback);
  /// A double > 0.
  double get_positive(const std::string& key);
  double get_positive(const std::string& key, double fallback);
  long long get_int(const std::string& key);
  long long get_int(const std::string& key, long long fallback);
  long long get_int_in(const std::string& key, long long lo, long long hi, long long fallback);
  bool get_bool(const std::string& key);
  bool get_bool(const std::string& key, bool fallback);
  std::string get_string(const std::string& key);
  std::string get_string(const std::string& key, const std::string& fallback);
  /// A string from a fixed set of choices.
  std::string get_choice(const std::string& key, const std::vector<std::string>& choices,
                         const std::string& fallback);
  /// A list of strings, each from a fixed set of choices.
  std::vector<std::string> get_choices(const std::string& key,
                                       const std::vector<std::string>& choices,
                                       const std::vector<std::string>& fallback);
  /// A list of doubles of length n (n = 0: any length).
  std::vector<double> get_doubles(const std::string& key, std::size_t n = 0);
  std::vector<double> get_doubles(const std::string& key, std::size_t n,
                                  const std::vector<double>& fallback);

  YamlMap get_map(const std::string& key);
  std::optional<YamlMap> get_map_optional(const std::string& key);
  /// A sequence of mappings.
  std::vector<YamlMap> get_map_list(const std::string& key);

  /// Throws ConfigError naming the first key of this mapping that was never read.
  void finish() const;

  /// "FILE:LINE: key 'prefix.key': msg" as a ConfigError.
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const;

  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

private:
  YAML::Node child(const std::string& key, bool required);
  std::string where(const std::string& key) const;
  double to_double(const YAML::Node& n, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> used_;
};

} // namespace asvnav::io
