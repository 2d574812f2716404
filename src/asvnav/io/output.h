#pragma once
// Output folder helpers shared by every subcommand: create --out, write summary.json and
// config.used.yaml.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace asvnav::io {

using Json = nlohmann::ordered_json;

/// Creates the folder (and parents); throws FileError on failure.
void make_dir(const std::string& dir);
/// Writes `j` pretty-printed to DIR/summary.json (or another name).
void write_json(const std::string& path, const Json& j);
/// Writes text to a file; throws FileError on failure.
void write_text(const std::string& path, const std::string& text);
/// Reads a whole file; throws FileError if absent.
std::string read_text(const std::string& path);

/// A C stream closed when it goes out of scope.
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
/// std::fopen, or a FileError "cannot open 'PATH': REASON".
std::FILE* open_or_throw(const std::string& path, const char* mode);

} // namespace asvnav::io
