#include "asvnav/io/output.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "asvnav/core/error.h"

namespace asvnav::io {

void make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw FileError("cannot create folder '" + dir + "': " + ec.message());
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f)
    throw FileError("cannot write '" + path + "'");
  f << text;
  if (!f)
    throw FileError("error writing '" + path + "'");
}

void write_json(const std::string& path, const Json& j) {
  write_text(path, j.dump(2) + "\n");
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f)
    throw FileError("cannot open '" + path + "'");
  // One read of the known size (a stringstream copy would grow its buffer step by step).
  const std::streamoff size = f.tellg();
  if (size < 0)
    throw FileError("cannot read '" + path + "'");
  std::string s(static_cast<std::size_t>(size), '\0');
  f.seekg(0);
  if (size > 0 && !f.read(s.data(), size))
    throw FileError("cannot read '" + path + "'");
  return s;
}

std::FILE* open_or_throw(const std::string& path, const char* mode) {
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f)
    throw FileError("cannot open '" + path + "': " + std::strerror(errno));
  return f;
}

} // namespace asvnav::io
