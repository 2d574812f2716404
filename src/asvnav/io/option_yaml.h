#pragma once
// Reading and writing an options struct through its table of keys (filter::OptionKey): the
// table gives each key's YAML path, member, unit conversion and range, so the loader, the
// writer of config.used.yaml and the messages (FILE:LINE: key 'a.b': ...) follow from it.
#include <span>
#include <string>
#include <vector>

#include "asvnav/filter/options.h"
#include "asvnav/io/yaml_reader.h"

namespace asvnav::io {

/// Reads one key's value from mapping `m` (its last path component `name`) into `ref`:
/// converts the file unit to SI and rejects a value outside the key's range.
void read_option_value(YamlMap& m, const std::string& name, const filter::OptionRef& ref,
                       double to_si, const filter::OptionRange& range);
/// The key's value in the file's unit, as YAML text.
std::string option_value_text(const filter::OptionRef& ref, double to_si);

/// Reads the keys of `keys` found in `m` (the struct's section; nested mappings follow the
/// paths) into `o`; absent keys keep their value. Calls finish() on every mapping it reads,
/// so unknown keys are rejected.
template <class Options>
void read_options(YamlMap& m, std::span<const filter::OptionKey<Options>> keys, Options& o,
                  const std::string& prefix = "") {
  std::vector<std::string> groups;
  for (const auto& k : keys) {
    const std::string path = k.path;
    if (path.compare(0, prefix.size(), prefix) != 0)
      continue;
    const std::string rest = path.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos) {
      if (m.has(rest))
        read_option_value(m, rest, k.ref(o), k.to_si, k.range);
      continue;
    }
    const std::string group = rest.substr(0, dot);
    bool seen = false;
    for (const auto& g : groups)
      seen = seen || g == group;
    if (seen)
      continue;
    groups.push_back(group);
    if (auto sub = m.get_map_optional(group))
      read_options(*sub, keys, o, prefix + group + ".");
  }
  m.finish();
}

/// Appends the keys of `o` under `section:` as YAML, in table order, each line with its doc
/// string as a comment. Throws Error if the table's keys of one mapping are not contiguous.
template <class Options>
void write_options(std::string& out, const std::string& section,
                   std::span<const filter::OptionKey<Options>> keys, const Options& options) {
  Options o = options;             // the table's references are to a mutable object
  std::vector<std::string> open;   // mappings of the previous key, outermost first
  std::vector<std::string> opened; // every mapping opened so far, as "a.b."
  out += section + ":\n";
  for (const auto& k : keys) {
    std::vector<std::string> parts;
    std::string path = k.path;
    for (std::size_t dot; (dot = path.find('.')) != std::string::npos; path.erase(0, dot + 1))
      parts.push_back(path.substr(0, dot));
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common])
      ++common;
    std::string prefix;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      prefix += parts[i] + ".";
      if (i < common)
        continue;
      for (const auto& g : opened)
        if (g == prefix)
          throw Error("option table: the keys of '" + section + "." + prefix +
                      "' are not contiguous");
      opened.push_back(prefix);
      out += std::string(2 * (i + 1), ' ') + parts[i] + ":\n";
    }
    open = parts;
    out += std::string(2 * (parts.size() + 1), ' ') + path + ": " +
           option_value_text(k.ref(o), k.to_si) + "  # " + k.doc + "\n";
  }
}

} // namespace asvnav::io
